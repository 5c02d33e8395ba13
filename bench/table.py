#!/usr/bin/env python3
"""bench/table.py - turns the JSON lines bench/run.sh collects into the
markdown tables of bench/results.md (issue 4).

usage: table.py RESULTS.jsonl OUT.md HEADER.md
Each line: {"volume", "tool": mc|mc33|fe, "threads", "rep", "r": the JSON that
`isosurf bench --json` or vtk_flying_edges printed}. Every time shown is the
median over the repeats (fresh processes) of that run's first / median.
"""
import json
import statistics
import sys
from collections import OrderedDict


def main(src, out, header):
    runs = OrderedDict()
    for line in open(src):
        row = json.loads(line)
        runs.setdefault((row["volume"], row["threads"]), {}).setdefault(row["tool"], []).append(row["r"])

    def med(rs, key, sub=None):
        vals = [r[key][sub] if sub else r[key] for r in rs]
        return statistics.median(vals) if vals else float("nan")

    def ms(x):
        return f"{x * 1e3:.1f}"

    def mib(rs):
        return f"{med(rs, 'peak_rss_mib'):.0f}" if rs else "-"

    def ratio(a, b):
        return f"{a / b:.2f}" if b > 0 else "-"

    t1 = ["| volume | thr | mc first | mc median | mc33 first | mc33 median | FE first | FE median "
          "| FE/mc median | FE/mc first | FE/mc33 median | FE/mc33 first |",
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    # The floor of each ratio is the one its own processes measured (mc's for
    # mc and FE, mc33's for mc33); the floor columns show mc's.
    t2 = ["| volume | thr | triangles mc | mc33 | FE | floor cold (read+write) | floor warm (read+write) "
          "| mc/floor first | mc/floor median | mc33/floor median | FE/floor first | FE/floor median "
          "| peak RSS MiB mc / mc33 / FE |",
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (vol, thr), tools in runs.items():
        mc, mc33, fe = tools.get("mc", []), tools.get("mc33", []), tools.get("fe", [])
        t = {name: (med(rs, "first"), med(rs, "median")) for name, rs in
             (("mc", mc), ("mc33", mc33), ("fe", fe)) if rs}
        nan = (float("nan"), float("nan"))
        mcf, mcm = t.get("mc", nan)
        m3f, m3m = t.get("mc33", nan)
        fef, fem = t.get("fe", nan)
        t1.append(f"| {vol} | {thr} | {ms(mcf)} | {ms(mcm)} | {ms(m3f)} | {ms(m3m)} | {ms(fef)} | {ms(fem)} "
                  f"| {ratio(fem, mcm)} | {ratio(fef, mcf)} | {ratio(fem, m3m)} | {ratio(fef, m3f)} |")
        tri = lambda rs: str(rs[0]["triangles"]) if rs else "-"
        cr, cw = med(mc, "floor", "cold_read"), med(mc, "floor", "cold_write")
        wr, ww = med(mc, "floor", "read"), med(mc, "floor", "write")
        cold, warm = med(mc, "floor", "cold_total"), med(mc, "floor", "total")
        warm33 = med(mc33, "floor", "total")
        t2.append(f"| {vol} | {thr} | {tri(mc)} | {tri(mc33)} | {tri(fe)} "
                  f"| {ms(cold)} ({ms(cr)}+{ms(cw)}) | {ms(warm)} ({ms(wr)}+{ms(ww)}) "
                  f"| {ratio(mcf, cold)} | {ratio(mcm, warm)} | {ratio(m3m, warm33)} "
                  f"| {ratio(fef, cold)} | {ratio(fem, warm)} "
                  f"| {mib(mc)} / {mib(mc33)} / {mib(fe)} |")
    with open(out, "w") as fp:
        fp.write(open(header).read())
        fp.write("\n## Times (ms)\n\n" + "\n".join(t1) + "\n")
        fp.write("\n## Triangles and the floor (ms)\n\n" + "\n".join(t2) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
