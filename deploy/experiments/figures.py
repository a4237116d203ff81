#!/usr/bin/env python3
"""The record's figures, drawn from the committed runs.csv alone (deploy/experiments/README.md).

  figures.py [NAME...]    figures/NAME.png for each experiment of FIGURES with committed data

One figure per figure group: its main measure (left) and its share of runs connected at the
end (right) against the varied value on the x axis, a line per value of the second key, mean
and standard deviation over the runs (the runs connected at the end, when the thesis counts
only those). One size, one resolution and the same words for every figure.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import record  # noqa: E402
from claims import levels, matches, mean, sd, values, with_column  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "..", "report"))
import figure_style  # noqa: E402  (one size, resolution and the same words as the reports)

SIZE, DPI = figure_style.SIZE, figure_style.DPI

# name: (x key, series key or None, y column, y words, connected runs only, derive) where derive adds columns
FIGURES = {
    "taxis": ("robots", "beta", "progress_final", "progress toward the beacon (final)", True, None),
    "taxis_obstacles": ("robots", "beta", "progress_final", "progress toward the beacon (final)", True, None),
    "taxis_noise": ("noise.level", "label", "progress_final", "progress toward the beacon (final)", True, None),
    "localisation": ("robots", "beta", "separation", "outsiders' minus insiders' distance to the centroid", True,
                     "separation"),
    "localisation_noise": ("noise.level", None, "separation", "outsiders' minus insiders' distance to the centroid",
                           True, "separation"),
    "area_estimators": ("robots", "beta", "area_upper_whole", "upper estimate of the area", False, None),
    "area_noise": ("noise.level", None, "area_whole", "area", False, None),
    "real_robots_turn": ("turn_rate", None, "split_step", "first split (step)", False, "split"),
    "concentric": ("low_beta", "robots", "gap", "group 1's minus group 0's distance to the centroid", True, "gap2"),
    "concentric3": ("mid_beta", "robots", "gap", "group 1's minus group 0's distance to the centroid", True, "gap3"),
    "radial": ("pref_beta", "radial_preset", "mindist_0_2_last10", "mean minimum distance, groups 0-2", True, "pref"),
    "axis": ("speed_ratio", None, "axial_ratio_second_half", "axial ratio (second half)", True, None),
    "axis60": ("speed_ratio", None, "axial_ratio_second_half", "axial ratio (second half)", True, None),
    "axis_noise": ("noise.level", "speed_ratio", "axial_ratio_second_half", "axial ratio (second half)", True, None),
    "cadence": ("cadence", "beta", "edge_connectivity_whole", "edge connectivity (whole run)", False, None),
    "alpha": ("alpha", "robots", "edge_connectivity_whole", "edge connectivity (whole run)", False, None),
    "alpha_size": ("robots", None, "edge_connectivity_whole", "edge connectivity (whole run)", False, None),
    "area_vs_noise": ("noise.level", "beta", "area_per_robot_whole", "area per robot (whole run)", False, None),
    "area_vs_cadence": ("cadence", "beta", "area_per_robot_whole", "area per robot (whole run)", False, None),
    "real_robots": ("beta", None, "split_step", "first split (step), 7 robots", False, "real_beta"),
    "concentric_noise": ("noise.level", None, "gap", "group 1's minus group 0's distance to the centroid", True,
                         "gap_fixed"),
    "concentric3_noise": ("noise.level", None, "gap", "group 1's minus group 0's distance to the centroid", True,
                          "gap_fixed"),
    "radial_size": ("robots", "radial_preset", "mindist_0_2_last10", "mean minimum distance, groups 0-2", True, None),
    "radial_noise": ("noise.level", "radial_preset", "mindist_0_2_last10", "mean minimum distance, groups 0-2", True,
                     None),
    "axis_size_beta": ("robots", "speed_ratio", "axial_ratio_second_half", "axial ratio (second half), betas 1-3",
                       True, None),
    "transition": None,
    "evolution": None,
    "evolution_p90": None,
    "real_robots_lost": None,
}
# The record's own columns in words; scenario keys are figure_style.key_words'.
COLUMN_WORDS = {"label": "noise on", "low_beta": "lower beta", "mid_beta": "middle beta", "pref_beta": "preferred beta",
                "radial_preset": "topology", "turn_rate": "turn rate (degrees per step)"}


# Values in words (a legend "noise on every source", "topology A").
VALUE_WORDS = {"all": "every source", "radio_2": "all but the radio (message loss 0.02)",
               "topology_a": "A", "topology_b": "B"}


def words_of(key):
    return COLUMN_WORDS.get(key) or figure_style.key_words(key)


def value_words(v):
    return VALUE_WORDS.get(v, v) if isinstance(v, str) else record.g(v)


def derived(runs, how):
    import record_ch4
    import record_ch6
    if how == "separation":
        return with_column(runs, "separation", record_ch4._sep)
    if how == "split":
        return with_column(runs, "split_step", record_ch4._split)
    if how in ("gap2", "gap3"):
        return record_ch6._groups(runs, "low_beta" if how == "gap2" else "mid_beta", connected=False)
    if how == "real_beta":  # the 7-robot beta rows of table 4.26
        return with_column([r for r in runs if r["label"] == "beta"], "split_step", record_ch4._split)
    if how == "gap_fixed":  # group_betas fixed by the file: the gap alone
        return with_column(runs, "gap", record_ch6._diff("group1_distance_last10", "group0_distance_last10"))
    if how == "pref":
        return with_column(runs, "pref_beta", record_ch6._second("radial_betas", 1))
    return runs


def draw(name, plt):
    spec = FIGURES[name]
    runs = record.read_runs(record.data_of(name))
    if spec is None:
        return draw_series(name, runs, plt)
    x, series, y, words, connected, how = spec
    runs = derived(runs, how) if how else runs
    fig, (a, b) = plt.subplots(1, 2, figsize=SIZE, dpi=DPI)
    xs = levels(runs, x)
    for sv in (levels(runs, series) if series else [None]):
        sel = [r for r in runs if series is None or matches(r, {series: sv})]
        pool = [r for r in sel if r.get("connected_final") == "1"] if connected else sel
        label = f"{words_of(series)} {value_words(sv)}" if series else None
        per_x = [values(pool, y, **{x: v}) for v in xs]
        pts = [(i, mean(vs), sd(vs) or 0) for i, vs in enumerate(per_x) if vs]
        a.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], marker="o", capsize=3, label=label)
        share = []
        for v in xs:
            c = [r for r in sel if matches(r, {x: v})]
            share.append(sum(1 for r in c if r.get("connected_final") == "1") / len(c) if c else None)
        b.plot([i for i, s in enumerate(share) if s is not None], [s for s in share if s is not None], marker="o",
               label=label)
    for ax in (a, b):
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels([record.g(v) if not isinstance(v, str) else v for v in xs])
        ax.set_xlabel(words_of(x))
    a.set_ylabel(words + ("\n(runs connected at the end)" if connected else ""), fontsize=9)
    b.set_ylabel("share of runs connected at the end", fontsize=9)
    b.set_ylim(-0.05, 1.05)
    fig.suptitle(record.EXPERIMENTS[name][3])
    if series:  # one legend for both panels, below them, where it covers no point
        handles, labels = b.get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=8, frameon=False)
        rows = -(-len(labels) // 4)
        fig.tight_layout(rect=(0, 0.045 * rows + 0.02, 1, 1))
    else:
        fig.tight_layout()
    return fig


def draw_series(name, runs, plt):
    fig, (a, b) = plt.subplots(1, 2, figsize=SIZE, dpi=DPI)
    if name == "transition":
        import csv
        with open(os.path.join(record.DATA, "transition", "series.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        steps = sorted({int(r["step"]) for r in rows})
        for col, ax, words in (("area", a, "area"), ("edge_connectivity", b, "edge connectivity")):
            by = {}
            for r in rows:
                if r[col] != "":
                    by.setdefault(int(r["step"]), []).append(float(r[col]))
            ax.plot(steps, [mean(by.get(s, [])) for s in steps])
            for t in (100000, 300000):
                ax.axvline(t, color="grey", linestyle=":")
            ax.set_xlabel("step")
            ax.set_ylabel(f"{words}, mean over the chains")
        fig.supxlabel("beta 1, then 20 from step 100,000 (dotted), then 1 from step 300,000 (dotted)", fontsize=9)
    elif name == "real_robots_lost":
        import record_ch4
        again = record.read_runs("real_robots_lost_replication")
        for ax, rs, fixed, words in ((a, runs, None, "the record's 7-robot runs (seeds 1-20)"),
                                     (b, again, 7, "fresh seeds 21-420 (beta 2, cadence 100)")):
            counts = record_ch4._first_lost(rs, 7, fixed)
            ax.bar(range(7), counts)
            ax.set_xticks(range(7))
            ax.set_xticklabels([str(i) for i in range(7)])
            ax.set_xlabel("robot")
            ax.set_ylabel("runs whose first split left it alone", fontsize=9)
            ax.set_title(words, fontsize=9)
    else:  # evolution
        gens = [float(r["generation"]) for r in runs]
        a.plot(gens, [float(r["best"]) for r in runs], label="best")
        a.plot(gens, [float(r["mean"]) for r in runs], label="mean")
        a.set_ylabel("fitness")
        a.legend(fontsize=8)
        b.plot(gens, [float(r["mean_genes"]) for r in runs], label="mean genes")
        b.plot(gens, [float(r["persistence"]) for r in runs], label="mean persistence")
        b.legend(fontsize=8)
        for ax in (a, b):
            ax.set_xlabel("generation")
    fig.suptitle(record.EXPERIMENTS[name][3])
    fig.tight_layout()
    return fig


def main(names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    done = []
    for name in names or FIGURES:
        if name not in record.present():
            continue
        fig = draw(name, plt)
        path = os.path.join(HERE, "figures", f"{name}.png")
        fig.savefig(path)
        plt.close(fig)
        done.append(path)
    print("\n".join(done) if done else "figures.py: no experiment with committed data")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
