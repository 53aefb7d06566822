"""``mmplan example NAME --out DIR``: write a shipped example as a folder to run and edit.

``DIR/configs/<task>.yaml`` (the example's task files, e.g. ``paper_eq13.yaml`` and
``paper_eq20.yaml``), ``DIR/robots/<robot>.urdf`` (the packaged robots they name) and
``DIR/README.md`` (the commands), laid out like the repository so that the README's
commands run unchanged inside ``DIR``. ``DIR`` is new (or an empty folder): an existing
file is never overwritten and nothing is written beside other files (exit 2). It is
built all-or-nothing (:func:`mmplan.output.output_folder`: a temporary sibling renamed
into place), so an error, Ctrl-C or SIGTERM never leaves half a folder.
``mmplan example --list`` lists the examples.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..data import example_files, examples
from ..exceptions import MmplanError
from ..output import output_folder, write_atomic
from .common import EXIT_OK, check_out_dir

README = """# mmplan example: {name}

Written by `mmplan example {name}`; edit the task files in `configs/` freely.

```bash
{commands}
```

`mmplan export out/{name}/{stem} --format rosbag2 -o out/{stem}.bag` turns a run into a
ROS 2 bag (see the README's "From plan to robot").
"""


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "example",
        help="write a shipped example (task files and robot) to a folder",
        description="Write a shipped example (its task files and the packaged robots "
        "they use) to a folder laid out like the repository, ready to run and edit.",
    )
    parser.add_argument("name", nargs="?", default=None, help="example name, e.g. paper")
    parser.add_argument("--out", type=Path, default=None, help="folder to write (default: NAME)")
    parser.add_argument("--list", action="store_true", help="list the examples and exit")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def run(args: argparse.Namespace) -> int:

    if args.list:
        for name, paths in examples().items():
            print(f"{name:<24} {' '.join(p.name for p in paths)}")
        return EXIT_OK
    if args.name is None:
        raise MmplanError(f"give an example name ({', '.join(examples())}) or --list")
    files = example_files(args.name)
    out = check_out_dir(args.out if args.out is not None else Path(args.name))
    written = write_example(out, args.name, files)
    if not args.quiet:
        print(f"wrote {len(written)} files to {out}; run them with:")
        print(_commands(args.name, files, out))
    return EXIT_OK


def write_example(out: Path, name: str, files: dict[str, Path]) -> list[Path]:
    """Write ``files`` (relative path -> shipped file) and a README as the new folder
    ``out`` (all-or-nothing); refused, with nothing written, when ``out`` exists and is
    not empty (a file in the way is named)."""
    relatives: dict[str, Path | None] = {**files, "README.md": None}

    def refuse_unless_empty(folder: Path) -> bool:
        clash = [str(folder / r) for r in relatives if _present(folder / r)]
        if clash:
            raise MmplanError(
                f"--out {out}: {', '.join(clash)} already exist(s); nothing written "
                "(choose another --out or remove them)"
            )
        if any(folder.iterdir()):
            raise MmplanError(
                f"--out {out} exists and is not empty; nothing written (an example is a "
                "new folder: choose another --out)"
            )
        return True

    configs = [Path(r) for r in files if r.startswith("configs/")]
    readme = README.format(
        name=name,
        commands=_commands(name, files, None),
        stem=configs[-1].stem,
    )
    with output_folder(out, replace=refuse_unless_empty) as folder:
        for relative, source in relatives.items():
            write_atomic(folder / relative, readme if source is None else source.read_bytes())
    return [out / relative for relative in relatives]


def _present(path: Path) -> bool:
    return path.exists() or path.is_symlink()


def _commands(name: str, files: dict[str, Path], out: Path | None) -> str:
    configs = [r for r in files if r.startswith("configs/")]
    cd = f"cd {out} && " if out is not None else ""
    if len(configs) == 2:
        return f"{cd}mmplan compare {' '.join(configs)} --out out/{name}"
    return "\n".join(f"{cd}mmplan run {c}" for c in configs)
