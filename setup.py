"""Where the package's parts live in the checkout (the metadata and the package data globs are in pyproject.toml).

Three source roots make the one ``telasto`` package:

- ``backend/telasto`` and ``jobs/telasto_jobs``: the Python code;
- ``frontend/`` is ``telasto.frontend``: the browser app's source, whose ``static/`` (the pages' JS and CSS, the
  vendored uPlot with its licence) is package data served at ``/static/...``;
- ``examples/studies`` is ``telasto.examples.studies``: the example study files.

``package_dir`` maps each to its place in the wheel, so a wheel and an editable install (``pip install -e .``)
take the files from where they are committed, with no copy step. At run time ``telasto.config.static_dir`` and
``examples_dir`` find them in the checkout or in the installed package.
"""

from setuptools import find_namespace_packages, setup

# Namespace packages: the data folders (library/seed, api/templates, ...) are packages too, so their files are
# package data. Caches are not.
NOT_CACHES = ["*__pycache__*"]
CODE = find_namespace_packages("backend", include=["telasto*"], exclude=NOT_CACHES) + find_namespace_packages(
    "jobs", include=["telasto_jobs*"], exclude=NOT_CACHES
)
MAPPED = {"telasto.frontend": "frontend", "telasto.examples.studies": "examples/studies"}
# The asset folders (static/js, ...) as packages of their own, as the seed folders are (frontend/node_modules is
# not one: only static/ is looked into).
ASSETS = [f"telasto.frontend.{name}" for name in find_namespace_packages("frontend", include=["static", "static.*"])]

setup(
    packages=[*CODE, *MAPPED, *ASSETS],
    package_dir={"telasto": "backend/telasto", "telasto_jobs": "jobs/telasto_jobs", **MAPPED},
)
