"""`maglev_cosim sweep`: parameter sweeps and Monte Carlo studies of a system on
dask.distributed — a LocalCluster on one machine, or any Dask deployment by its scheduler's
address.

- `spec`: the TOML specification and its deterministic expansion into runs;
- `task`: one run on a worker (the Rust master, then `maglev-metrics` on its CSV);
- `engine`: planning (run hashes), the Dask client, resume, the progress bar;
- `table`: the journal (`runs.jsonl`) and the results table (`results.csv`, Parquet);
- `plots`: heat maps, Monte Carlo histograms and scatter plots.
"""

from .engine import Summary, run_sweep  # noqa: F401
from .spec import Spec, load  # noqa: F401
