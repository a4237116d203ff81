"""swarm_movie.py: a movie of one run, drawn as swarm view draws it.

Used by swarm_report.py --movie. Every step of poses.csv is a frame (poses are
recorded every pose_interval steps, 100 by default: a 100,000-step run makes
1,001 frames, 40 s at 25 frames per second): robots as discs with their
heading, coloured by state (dead: grey), the links within the radio range R
(red and dashed: within R but in two components of the graph the radio
delivered, a partition), the trails of the last frames, the obstacles, the
beacon (an arrow at the edge when it is outside the view), a scale bar of R,
the step and the simulated time. Frames are piped to ffmpeg (Debian's ffmpeg:
movie.mp4, H.264); without ffmpeg they become movie.gif (Pillow, which Debian's
python3-matplotlib brings).
"""

import csv
import math
import os
import shutil
import subprocess
import tempfile

# The palette of deploy/view/page/view.js.
STATES = ["forward", "back", "random", "spin", "reverse", "escape", "stop"]
STATE_COLOURS = ["#2b7bba", "#d7301f", "#f0a30a", "#7b3294", "#8c510a", "#1a9850", "#555555"]
DEAD = "#bbbbbb"
TRAIL = 30
FPS = 25  # frames per second of the movie: one frame per recorded pose step


def read_frames(run_dir):
    """[(step, [pose dict, ...]), ...] in step order, from poses.csv."""
    frames = {}
    with open(os.path.join(run_dir, "poses.csv"), newline="") as f:
        for row in csv.DictReader(f):
            frames.setdefault(int(row["step"]), []).append({
                "id": int(row["robot"]), "x": float(row["x"]), "y": float(row["y"]),
                "theta": float(row["theta"]), "state": int(row["state"]), "alive": row["alive"] == "1",
                "part": int(row.get("delivered_component") or 0)})
    return sorted(frames.items())


def _obstacles(scenario):
    obs = scenario.get("obstacles") or []  # a run's scenario.yaml has `thesis_gaps` resolved into its discs
    out = []
    for o in obs:
        if isinstance(o, dict) and "disc" in o:
            out.append(("disc",) + tuple(float(v) for v in o["disc"]))
        elif isinstance(o, dict) and "polygon" in o:
            out.append(("polygon", [(float(p[0]), float(p[1])) for p in o["polygon"]]))
    return out


def write_movie(run, out_dir, plt, subtitle):
    """Writes movie.mp4 (or movie.gif) into out_dir; returns its path."""
    from matplotlib.patches import Circle, Polygon
    from matplotlib.lines import Line2D

    s = run.scenario
    comm = float(run.key("comm_range"))
    body = float(run.key("body_radius"))
    step_ms = float(run.key("step_ms"))
    frames = read_frames(run.path)
    if not frames:
        raise ValueError(f"{run.path}/poses.csv: no poses")
    # One view for the whole movie: every pose of the run, half a range around.
    xs = [p["x"] for _, ps in frames for p in ps]
    ys = [p["y"] for _, ps in frames for p in ps]
    x0, x1 = min(xs) - comm / 2, max(xs) + comm / 2
    y0, y1 = min(ys) - comm / 2, max(ys) + comm / 2
    side = max(x1 - x0, y1 - y0, 2 * comm)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    x0, x1, y0, y1 = cx - side / 2, cx + side / 2, cy - side / 2, cy + side / 2
    beacon = s.get("beacon") or {}
    beacon_on = bool(beacon.get("enabled", False))
    bx, by = float(beacon.get("x", 0)), float(beacon.get("y", 1000))
    obstacles = _obstacles(s)

    tmp = tempfile.mkdtemp(prefix="swarm-movie-")
    try:
        trails = {}
        for k, (step, poses) in enumerate(frames):
            fig = plt.figure(figsize=(6.4, 7.2), dpi=100)  # 640 x 720: even sizes for H.264
            ax = fig.add_axes([0.02, 0.02, 0.96, 0.96 * 6.4 / 7.2])
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_facecolor("#fcfcfa")
            for o in obstacles:
                if o[0] == "disc":
                    ax.add_patch(Circle((o[1], o[2]), o[3], color="#9a9a9a"))
                else:
                    ax.add_patch(Polygon(o[1], closed=True, color="#9a9a9a"))
            if beacon_on:
                if x0 <= bx <= x1 and y0 <= by <= y1:
                    ax.add_patch(Circle((bx, by), side / 60, facecolor="#f5c400", edgecolor="#a08000"))
                else:
                    a = math.atan2(by - cy, bx - cx)
                    ex, ey = cx + math.cos(a) * side * 0.44, cy + math.sin(a) * side * 0.44
                    ax.annotate("beacon", xy=(ex + math.cos(a) * side * 0.04, ey + math.sin(a) * side * 0.04),
                                xytext=(ex - math.cos(a) * side * 0.05, ey - math.sin(a) * side * 0.05),
                                arrowprops={"color": "#a08000", "width": 2, "headwidth": 8}, color="#806000",
                                fontsize=8, ha="center")
            alive = [p for p in poses if p["alive"]]
            parts = len({p["part"] for p in alive})
            for i, a in enumerate(alive):
                for b in alive[i + 1:]:
                    if math.hypot(a["x"] - b["x"], a["y"] - b["y"]) <= comm:
                        if a["part"] != b["part"]:  # in range, but the radio carried nothing between them
                            ax.add_line(Line2D([a["x"], b["x"]], [a["y"], b["y"]], color=(0.84, 0.1, 0.11, 0.8),
                                               lw=1.0, ls="--"))
                        else:
                            ax.add_line(Line2D([a["x"], b["x"]], [a["y"], b["y"]], color=(0.24, 0.35, 0.63, 0.25),
                                               lw=0.8))
            for p in poses:
                t = trails.setdefault(p["id"], [])
                t.append((p["x"], p["y"]))
                del t[:-TRAIL]
                if len(t) > 1:
                    ax.add_line(Line2D([q[0] for q in t], [q[1] for q in t], color=(0, 0, 0, 0.18), lw=0.8))
            rad = max(body, side / 160)
            for p in poses:
                colour = STATE_COLOURS[p["state"]] if p["alive"] and 0 <= p["state"] < len(STATES) else DEAD
                ax.add_patch(Circle((p["x"], p["y"]), rad, facecolor=colour, edgecolor=(0, 0, 0, 0.5), lw=0.8))
                ax.add_line(Line2D([p["x"], p["x"] + 1.6 * rad * math.cos(p["theta"])],
                                   [p["y"], p["y"] + 1.6 * rad * math.sin(p["theta"])], color="black", lw=0.8))
            bar_x, bar_y = x0 + side * 0.03, y0 + side * 0.03
            ax.add_line(Line2D([bar_x, bar_x + comm], [bar_y, bar_y], color="#333", lw=1.5))
            ax.text(bar_x, bar_y + side * 0.012, f"R = {comm:g} units", fontsize=8, color="#333")
            fig.text(0.02, 0.975, f"{run.name}: step {step}, {step * step_ms / 1000:.1f} s simulated",
                     fontsize=11, va="top")
            fig.text(0.02, 0.945, subtitle + (f"; radio partitioned: {parts} delivered components" if parts > 1 else ""),
                     fontsize=8, color="#b2182b" if parts > 1 else "#444", va="top")
            handles = [Line2D([], [], marker="o", ls="", color=c, label=n) for n, c in zip(STATES, STATE_COLOURS)]
            handles.append(Line2D([], [], marker="o", ls="", color=DEAD, label="dead"))
            fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.01, 0.925), ncol=8, fontsize=7,
                       frameon=False, handletextpad=0.1, columnspacing=0.8)
            fig.savefig(os.path.join(tmp, f"frame-{k:05d}.png"))
            plt.close(fig)
        fps = FPS
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg:
            path = os.path.join(out_dir, "movie.mp4")
            r = subprocess.run([ffmpeg, "-y", "-loglevel", "error", "-framerate", str(fps), "-i",
                                os.path.join(tmp, "frame-%05d.png"), "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                "-movflags", "+faststart", path], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"ffmpeg: {r.stderr.strip()}")
        else:
            from PIL import Image
            path = os.path.join(out_dir, "movie.gif")
            images = [Image.open(os.path.join(tmp, f"frame-{k:05d}.png")).convert("P", palette=Image.ADAPTIVE)
                      for k in range(len(frames))]
            images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
        # The middle frame beside it, for a quick look (and a README).
        shutil.copy(os.path.join(tmp, f"frame-{len(frames) // 2:05d}.png"), os.path.join(out_dir, "movie-frame.png"))
        return path
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
