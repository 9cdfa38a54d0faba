import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

# BLAS on one thread for the whole suite, as in the study runner and the CLI: small dense
# systems are 3-60x slower with an oversubscribed BLAS on a 2-core machine, and results must
# not depend on the thread count.
from threadpoolctl import threadpool_limits  # noqa: E402

_BLAS = threadpool_limits(limits=1, user_api="blas")
