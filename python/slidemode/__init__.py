"""slidemode: sliding-mode control in Python, on slidemode's Rust simulator.

```python
import slidemode
run = slidemode.run("scenarios/pendulum_pd.toml", overrides={"controller.law.kp[0]": 150.0})
run.metrics["errors"]["theta"]["rms"]          # the numbers of the CLI's metrics.json
run.timeseries[["time", "output.theta"]]         # a pandas DataFrame, units in .attrs["units"]
table = slidemode.sweep("scenarios/pendulum_pd.toml",
                        {"controller.law.kp[0]": [60.0, 110.0, 160.0],
                         "plant.mass": slidemode.relative(0.2)}, runs=50, seed=7)
z = slidemode.differentiate(y, dt=1e-3, method="levant", order=2, lipschitz=5.0)
```
"""

from __future__ import annotations

from . import blocks
from ._control import from_control, to_control
from ._api import (
    CallablePlant,
    Plant,
    DivergedError,
    Run,
    ScenarioError,
    differentiate,
    normal,
    read_summary,
    relative,
    run,
    sweep,
    uniform,
)

__all__ = [
    "blocks",
    "CallablePlant",
    "DivergedError",
    "Plant",
    "Run",
    "ScenarioError",
    "differentiate",
    "from_control",
    "normal",
    "read_summary",
    "relative",
    "run",
    "sweep",
    "to_control",
    "uniform",
]
__version__ = "0.1.0"
