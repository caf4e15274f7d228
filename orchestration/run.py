"""``python orchestration/run.py <scenario> [options]``: run an SSP scenario (see ``--help``).

Works as a plain script (or as ``python -m orchestration.run``) once the project is installed
(``pip install -e .``), and leaves with its real exit status
(:func:`orchestration.errors.exit_with`).
"""

from orchestration.cli import main
from orchestration.errors import exit_with

if __name__ == "__main__":
    exit_with(main)
