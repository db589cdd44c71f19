"""`mrbench bench`: what the paper experiment costs on this machine, measured on the real
code (`measure`), projected over its real job list (`project`), shown in a table (`table`)."""

from mrbench.bench.measure import bench
from mrbench.bench.table import table

__all__ = ["bench", "table"]
