"""``mmplan example NAME --out DIR``: write a shipped example as a folder to run and edit.

``DIR/configs/<task>.yaml`` (the example's task files, e.g. ``paper_eq13.yaml`` and
``paper_eq20.yaml``), ``DIR/robots/<robot>.urdf`` (the packaged robots they name) and
``DIR/README.md`` (the commands), laid out like the repository so that the README's
commands run unchanged inside ``DIR``. Existing files are never overwritten: if one is in
the way nothing is written (exit 2). ``mmplan example --list`` lists the examples.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..exceptions import MmplanError
from ..output import write_atomic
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
    from ..data import example_files, examples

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
    """Write ``files`` (relative path -> shipped file) and a README into ``out``; checks
    that none exists first, so nothing is written when one would be overwritten."""
    targets = {out / relative: source for relative, source in files.items()}
    targets[out / "README.md"] = None  # type: ignore[assignment]
    clash = [str(path) for path in targets if path.exists() or path.is_symlink()]
    if clash:
        raise MmplanError(
            f"--out {out}: {', '.join(clash)} already exist(s); nothing written "
            "(choose another --out or remove them)"
        )
    configs = [Path(r) for r in files if r.startswith("configs/")]
    readme = README.format(
        name=name,
        commands=_commands(name, files, None),
        stem=configs[-1].stem,
    )
    written = []
    for path, source in targets.items():
        write_atomic(path, readme if source is None else source.read_bytes())
        written.append(path)
    return written


def _commands(name: str, files: dict[str, Path], out: Path | None) -> str:
    configs = [r for r in files if r.startswith("configs/")]
    cd = f"cd {out} && " if out is not None else ""
    if len(configs) == 2:
        return f"{cd}mmplan compare {' '.join(configs)} --out out/{name}"
    return "\n".join(f"{cd}mmplan run {c}" for c in configs)
