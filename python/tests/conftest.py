"""Paths the tests share: the source tree (scenarios) and the CLI (SERVOPNEU_CLI)."""
import os
import sys

SOURCE = os.environ.get("SERVOPNEU_SOURCE_DIR",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CLI = os.environ.get("SERVOPNEU_CLI", "")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def scenario_path(*parts):
    return os.path.join(SOURCE, "scenarios", *parts)
