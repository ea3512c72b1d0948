#!/usr/bin/python3
"""Runs a command (one OpenMP thread unless OMP_NUM_THREADS is set) and samples its VmRSS every 5 ms:
prints the peak, when it happened, and the timeline in 20 buckets (max and min of each), to tell a
transient peak from the steady stepping, the configuration building or the end-of-run output.

    /usr/bin/python3 bench/rss_timeline.py build/froth run CASE --out DIR -t 1 -q
"""
import os
import subprocess
import sys
import time


def main():
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    env.setdefault("OMP_WAIT_POLICY", "passive")  # froth would re-execute itself to set it
    process = subprocess.Popen(sys.argv[1:], env=env)
    samples = []
    start = time.time()
    while process.poll() is None:
        try:
            with open("/proc/%d/status" % process.pid) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        samples.append((time.time() - start, int(line.split()[1])))
        except (FileNotFoundError, ProcessLookupError):
            break
        time.sleep(0.005)
    if not samples:
        sys.exit("no samples (the command ended at once?)")
    peak = max(samples, key=lambda s: s[1])
    end = samples[-1][0]
    print("peak VmRSS %d kB at %.2f s of %.2f s (exit %s)" % (peak[1], peak[0], end, process.wait()))
    buckets = 20
    for b in range(buckets):
        low, high = end * b / buckets, end * (b + 1) / buckets
        inside = [s[1] for s in samples if low <= s[0] < high]
        if inside:
            print("%6.2f-%6.2f s: max %7d kB  min %7d kB" % (low, high, max(inside), min(inside)))


if __name__ == "__main__":
    main()
