"""The command-line conventions of swarm report (swarm_report.py for runs, sweep_report.py for
sweeps): --version as every swarm binary prints it, and bad arguments as one line and exit 2."""
import argparse
import os


def version_line():
    """swarm_report VERSION (commit HASH), from swarm_version.txt beside this script (written by CMake)."""
    try:
        with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "swarm_version.txt")) as f:
            version, commit = (f.read().split() + ["unknown", "unknown"])[:2]
    except OSError:
        version, commit = "unknown", "unknown"
    return f"swarm_report {version} (commit {commit})"


class OneLineParser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr and exit 2, as every swarm binary."""

    def error(self, message):
        self.exit(2, f"swarm_report: {message} (see swarm report --help)\n")
