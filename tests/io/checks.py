"""What the file-check scripts of tests/io share: collect failures, report them all, exit 1 if any."""
import sys

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def report(name):
    """Prints every failure and exits 1, or says that all checks passed."""
    for failure in failures:
        print("FAIL:", failure)
    if failures:
        sys.exit(1)
    print(f"{name}: all checks passed")
