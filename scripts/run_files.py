"""The names of the files in a `swarmdrive run` folder (docs/outputs.md), for the Python scripts.

The run's own files mirror include/swarmdrive/common/run_files.hpp, constant for constant
(kSummary -> SUMMARY, ...); tests/unit/common_run_files_test.cpp fails when the two lists differ.
FCD_CHECK is the one file a script adds (scripts/check_fcd.py).
"""

SUMMARY = "summary.json"  # the run's summary
SUMMARY_TMP = "summary.json.tmp"  # summary being written
CYCLES = "cycles.csv"  # one row per SUMO step
TRIPINFO = "tripinfo.xml"  # SUMO's --tripinfo-output
COLLISIONS = "collisions.xml"  # SUMO's --collision-output
FCD = "fcd.xml"  # SUMO's --fcd-output (--fcd)
SUMO_LOG = "sumo.log"  # SUMO's --log and start-up
SNAPSHOTS_DIR = "snapshots"  # the cycle dumps (a folder)
NO_TELEPORT_TYPE = "ego_no_teleport.add.xml"  # the ego's no-teleport vType

# Every file a run writes directly into its folder (SNAPSHOTS_DIR is a folder of its own), in
# run_files::kAll's order.
ALL = (SUMMARY, SUMMARY_TMP, CYCLES, TRIPINFO, COLLISIONS, FCD, SUMO_LOG, NO_TELEPORT_TYPE)

# Written by scripts/check_fcd.py into the run folder, not by the run.
FCD_CHECK = "fcd_check.json"
