"""Build script: everything is in pyproject.toml except the package layout, which maps the
repository's top-level ``robots/`` and ``configs/`` (where they stay) into the wheel as
the package data ``mmplan.data.robots`` and ``mmplan.data.configs`` (see
``src/mmplan/data/__init__.py``). pyproject.toml's tables cannot list found packages and
mapped ones together, hence this file."""

from setuptools import find_packages, setup

DATA = {"mmplan.data.robots": "robots", "mmplan.data.configs": "configs"}

setup(
    packages=[*find_packages("src"), *DATA],
    package_dir={"": "src", **DATA},
    package_data={
        "mmplan": ["py.typed"],
        "mmplan.data.robots": ["*.urdf"],
        "mmplan.data.configs": ["*.yaml"],
    },
)
