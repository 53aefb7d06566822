"""The layout shared by :mod:`mmplan.kernels.daqp` and :mod:`mmplan.limits.daqp_native`:
the sizes of DAQP 0.11's C structs, its flags, and the int64 fields of a workspace's
descriptor (``D_*``) and of a compiled evaluation's table (``L_*``). Constants only (a
leaf module: both sides import it, neither imports the other at load)."""

PROBLEM_INT64 = 10  # DAQPProblem, int64 words
RESULT_INT64 = 8  # DAQPResult
WORKSPACE_INT64 = 128  # >= sizeof(DAQPWorkspace) = 328 bytes: 1 KiB, zeroed
#: DAQPResult as int32 words (64 bytes): ``exitflag`` is word 8.
RESULT_WORDS = 16
EXITFLAG_WORD = 8
#: ``daqp_update_ldp``'s mask of ``Model.update(f=, A=, bupper=, blower=, sense=)``:
#: ``DAQP_UPDATE_M | _v | _d | _sense``.
UPDATE = 2 | 4 | 8 | 16
#: DAQP's infinity and its sense flags (those of :mod:`mmplan.limits.bounded_solve`).
INF = 1e30
ACTIVE = 1
# DAQP reads this bit as DAQP_LOWER (a bound active at its lower value); mmplan sets it
# for a bound at its upper value, so each warm start names the other side of the
# bounds it holds and DAQP takes extra iterations to correct it. Kept as it is: the
# solution DAQP stops at (within its tolerances) depends on where it starts, and the
# shipped plans with bounds active are pinned to the bit.
UPPER = 2
EQUALITY = 5  # ACTIVE | IMMUTABLE

# a workspace's descriptor (int64 fields): what mmplan.kernels.daqp reads
D_STATE = 0  # 0: not set up, 1: set up, -1: its setup failed
D_N = 1  # variables
D_M = 2  # constraints: n bounds, then the rows of A
D_EQ = 3  # equality rows (the first rows of A)
D_ROWS = 4  # rows of A
D_PROBLEM = 5  # addresses: the DAQPProblem, DAQPWorkspace, DAQPResult, setup time (double)
D_WORK = 6
D_RESULT = 7
D_TIME = 8
D_F = 9  # addresses: f (n,), A (rows, n), bupper, blower (m,), sense (m,) int32, x (n,),
D_A = 10  # lam (m,)
D_UPPER = 11
D_LOWER = 12
D_SENSE = 13
D_X = 14
D_LAM = 15
DESCRIPTOR = 16

#: What the workspace solve returns where the workspace could not be set up.
NOT_SET_UP = -1000
#: What a compiled bounded solve returns: the closed form kept (no bound or row
#: active), the hard or the relaxed problem solved, neither feasible, a workspace's
#: setup failed.
KEPT, HARD, RELAXED, INFEASIBLE, SETUP_FAILED = 0, 1, 2, 3, 4

# a compiled evaluation's table (int64 fields; mmplan.generators.compiled_bounded)
L_NV = 0  # sizes: coordinates, task rows, Pfaffian rows, objectives
L_M = 1
L_K = 2
L_N = 3
L_FIRST = 4  # 1: the relaxed problem alone (a damped generator), else 0
L_J = 5  # addresses of the evaluation's terms (FusedEvaluation's views): J (m, nv),
L_A = 6  # A (k, nv), the task drift (m,), A' q' (k,), q0'' (nv,), Ll, Lv (m,), Lc (k,)
L_DRIFT = 7
L_A_DRIFT = 8
L_Q0 = 9
L_LL = 10
L_LV = 11
L_LC = 12
L_LIMITS = 13  # the joint limits' table (4, nv) (0: none)
L_LOWER = 14  # the box (nv,) each, written by fused_box_step
L_UPPER = 15
L_PAIR = 16  # the workspaces' descriptors without rows (2, DESCRIPTOR)
L_WARM = 17  # the solver's warm start (nv,) int32 and its info (2,) int64
L_INFO = 18
L_RESULT = 19  # s (m), b_J (m), b_A (k)
L_ACTIVE = 20  # active bounds (nv,) bool (q'' goes into the evaluation's output)
LANE = 21
