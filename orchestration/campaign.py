"""``python orchestration/campaign.py <scenario> --dispersions FILE --runs N [options]``: a Monte
Carlo campaign of a scenario on Dask (see ``--help`` and :mod:`orchestration.campaigns.cli`).

Like ``run.py`` it works as a plain script (or ``python -m orchestration.campaign``) once the
project is installed, and leaves with its real exit status.
"""

from orchestration.campaigns.cli import main
from orchestration.errors import exit_with

if __name__ == "__main__":
    exit_with(main)
