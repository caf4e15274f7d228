"""``python orchestration/campaign.py <scenario> --dispersions FILE --runs N [options]``: a Monte
Carlo campaign of a scenario on Dask (see ``--help`` and :mod:`orchestration.campaigns.cli`).

Like ``run.py`` it works as a plain script (or ``python -m orchestration.campaign``) once the
project is installed, and leaves with its real exit status through ``os._exit`` after flushing.
"""

import os
import sys
import traceback

from orchestration.campaigns.cli import main

if __name__ == "__main__":
    status = 1
    try:
        status = main()
    except BaseException:
        traceback.print_exc()
        status = 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
