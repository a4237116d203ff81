"""One look for every figure the project draws: swarm_report.py (a run's), sweep_report.py (a sweep's)
and deploy/experiments/figures.py (the record's).

- SIZE and DPI: every PNG is 880 x 506 pixels;
- key_words(key): a scenario key in words, the same in axis labels, legends and subtitles, read from
  the key's name (the key table's, `swarm keys`), so "noise.message_loss" is "message loss"
  everywhere and never "noise 2 %".
tests/integration/figure_rules_test.py holds every figure of the three programs to these rules and to
the others of issue 21 (ticks at the swept values, no overlapping labels, axes fitted to the data).
"""

SIZE = (8.0, 4.6)
DPI = 110

# Keys whose name alone does not read well; every other key is its name with "_" and "." as spaces
# (its last part for noise.* and readings.*).
_WORDS = {
    "noise.level": "noise level",
    "noise.ir": "IR noise",
    "noise.actuator": "actuator noise",
    "noise.light": "light noise",
    "beacon.enabled": "beacon",
    "evolution.genome": "genome",
}


def key_words(key):
    """A scenario key in words: 'speed_ratio' -> 'speed ratio', 'noise.message_loss' -> 'message loss'."""
    if key in _WORDS:
        return _WORDS[key]
    if key.startswith(("noise.", "readings.", "evolution.", "view.")):
        key = key.split(".", 1)[1]
    return key.replace("_", " ").replace(".", " ")
