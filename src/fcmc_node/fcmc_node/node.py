"""The fuel control and monitoring computer as its own process: ``fcmc_node --ros-args -p unit:=fcmc_1``."""
from avionics_ros.lockstep import unit_entry_points

from .core import make_core

make_node, main = unit_entry_points(make_core)

if __name__ == "__main__":
    raise SystemExit(main())
