#!/usr/bin/python3
"""Live view of a running CEMRL graph: the belief against the true task, and velocity.

usage: belief_monitor.py [--ns NS] [--tty] [--window SECONDS] [--rate HZ]
                         [--duration SECONDS] [--transition-topic T] [--belief-topic B]

Subscribes to the graph's `transition` (cemrl_ros/Transition) and `belief`
(cemrl_ros/TaskBelief) topics and shows, over the last --window seconds (scrolling):
  - z, the task code of the most likely class, with its spread (mean +/- 2 sqrt(var)),
    against the true task parameter (the transition's task.params[0], ground truth);
  - the class probabilities q(y | context);
  - the torso's forward velocity (the transition's forward_velocity, ground truth)
    against the goal (task.params[0]: m/s for goal_velocity, +/-1 for goal_direction).
As a matplotlib window by default, or with --tty as text rows with sparklines redrawn in
place (curses), for a robot reached over ssh without X. q or Ctrl-C quits.

Topic names are relative: they resolve in --ns (e.g. cheetah_1 for a graph launched with
ns:=cheetah_1), else in this node's namespace (ROS_NAMESPACE, __ns:=), else the root.
Time is the transitions' header stamps (the sim's clock), relative to the first one.
Debian 12 has no rqt; on a full ROS install `rqt_plot /belief/z[0]` shows the same data.
"""
import argparse
import collections
import locale
import math
import os
import sys
import threading
import time

import roslib.message
import rospy

# Looked up as rostopic does, through the ROS package path: the message module exists
# only in a built workspace (devel/ or install/), which must be sourced.
Transition = roslib.message.get_message_class("cemrl_ros/Transition")
TaskBelief = roslib.message.get_message_class("cemrl_ros/TaskBelief")
if Transition is None or TaskBelief is None:
    sys.exit("belief_monitor: no cemrl_ros/Transition or cemrl_ros/TaskBelief message: "
             "source the workspace's devel/setup.bash (or install/setup.bash) first")


class Series:
    """What the callbacks collect and the views draw, behind one lock (rospy calls back
    from its own threads while the view reads)."""

    def __init__(self, window):
        self.window = window
        self.lock = threading.Lock()
        self.t0 = None
        # transitions: (t, goal, velocity); beliefs: (t, z, 2 sqrt(var), probs). A belief
        # carries its transition's stamp, so both share one time axis, and z is drawn
        # against the task (the goal) that was true at that time.
        self.tr = collections.deque()
        self.be = collections.deque()
        self.last_tr = None
        self.last_be = None
        self.n_tr = 0
        self.n_be = 0
        self.arrivals_tr = collections.deque(maxlen=50)
        self.arrivals_be = collections.deque(maxlen=50)
        self.truth_seen = [math.inf, -math.inf]
        self.topics = ("transition", "belief")  # as resolved, for the waiting message

    def _rel(self, stamp):
        t = stamp.to_sec()
        if self.t0 is None:
            self.t0 = t
        return t - self.t0

    def _trim(self, now):
        for d in (self.tr, self.be):
            while d and d[0][0] < now - self.window:
                d.popleft()

    def _check_backwards(self, stamp):
        # A sim restarted under use_sim_time starts its clock again: stamps go backwards,
        # and the old samples would be drawn on top of the new ones. Start afresh.
        if self.t0 is not None and self.tr and stamp.to_sec() - self.t0 < self.tr[-1][0] - 1.0:
            self.tr.clear()
            self.be.clear()
            self.truth_seen = [math.inf, -math.inf]
            self.t0 = None

    def on_transition(self, msg):
        with self.lock:
            self.n_tr += 1
            self.arrivals_tr.append(time.monotonic())
            self.last_tr = msg
            # The reset message carries only the initial state: no step, no velocity.
            if msg.reset or not msg.task.params:
                return
            self._check_backwards(msg.header.stamp)
            t = self._rel(msg.header.stamp)
            goal = msg.task.params[0]
            self.tr.append((t, goal, msg.forward_velocity))
            self.truth_seen = [min(self.truth_seen[0], goal), max(self.truth_seen[1], goal)]
            self._trim(t)

    def on_belief(self, msg):
        with self.lock:
            self.n_be += 1
            self.arrivals_be.append(time.monotonic())
            self.last_be = msg
            if not msg.z:
                return
            t = self._rel(msg.header.stamp)
            spread = [2.0 * math.sqrt(max(v, 0.0)) for v in msg.z_variance]
            self.be.append((t, list(msg.z), spread, list(msg.class_probs)))
            self._trim(t)

    def truth_range(self):
        with self.lock:
            return [] if self.truth_seen[0] > self.truth_seen[1] else list(self.truth_seen)

    @staticmethod
    def rate(arrivals):
        """Messages per second over the last arrivals, 0 when they stopped coming."""
        if len(arrivals) < 2 or time.monotonic() - arrivals[-1] > 2.0:
            return 0.0
        return (len(arrivals) - 1) / max(arrivals[-1] - arrivals[0], 1e-9)

    def snapshot(self):
        with self.lock:
            return (list(self.tr), list(self.be), self.last_tr, self.last_be, self.n_tr,
                    self.n_be, self.rate(self.arrivals_tr), self.rate(self.arrivals_be),
                    self.arrivals_tr[-1] if self.arrivals_tr else None,
                    self.arrivals_be[-1] if self.arrivals_be else None)


def task_text(tr):
    if tr is None:
        return "task ?"
    task = tr.task
    params = " ".join(f"{p:+.2f}" for p in task.params)
    return f"episode {tr.episode} step {tr.step}  task {task.name or '?'} #{task.index} [{params}]"


def waiting_text(series, n_tr, n_be):
    """What is missing, by topic name, while a topic has sent nothing (a wrong --ns shows
    here); None once both flow."""
    missing = [t for t, n in zip(series.topics, (n_tr, n_be)) if n == 0]
    return "waiting for " + " and ".join(missing) if missing else None


def belief_text(be):
    if be is None:
        return "belief ?"
    return (f"k*={be.most_likely_class}  context {be.context_length}  model v{be.model_version}")


# ---------------------------------------------------------------------------------------
# Terminal view

# Width of a row's label and value, before its sparkline.
LABEL_W = 32
SPARK_UTF8 = "▁▂▃▄▅▆▇█"
SPARK_ASCII = "_.-=+*#@"


def sparkline(values, width, lo, hi, chars):
    """The last `width` values as one character each, scaled to [lo, hi]; NaN: blank."""
    values = values[-width:]
    out = []
    span = hi - lo if hi > lo else 1.0
    for v in values:
        if v is None or math.isnan(v):
            out.append(" ")
            continue
        k = int((min(max(v, lo), hi) - lo) / span * (len(chars) - 1) + 0.5)
        out.append(chars[k])
    return "".join(out)


def resample(samples, width, window, now):
    """Samples (t, value) onto `width` equal time bins ending at `now` (the latest value
    of each bin; NaN where a bin is empty), so a sparkline's x axis is time."""
    bins = [math.nan] * width
    for t, v in samples:
        k = int((t - (now - window)) / window * width)
        if 0 <= k < width:
            bins[k] = v
    return bins


def tty_rows(series, ns, width, chars):
    """The text rows of the terminal view (separate from curses, so it can be tested and
    printed without a terminal)."""
    tr, be, last_tr, last_be, n_tr, n_be, r_tr, r_be, a_tr, a_be = series.snapshot()
    rows = [f"cemrl belief monitor  ns {ns or '/'}   window {series.window:.0f} s   q: quit"]
    now_wall = time.monotonic()
    age_tr = f"{now_wall - a_tr:.1f} s ago" if a_tr else "none yet"
    age_be = f"{now_wall - a_be:.1f} s ago" if a_be else "none yet"
    rows.append(f"transitions {n_tr} ({r_tr:.1f}/s, last {age_tr})   "
                f"beliefs {n_be} ({r_be:.1f}/s, last {age_be})")
    rows.append(waiting_text(series, n_tr, n_be) or
                task_text(last_tr) + "   " + belief_text(last_be))
    rows.append("")
    spark_w = max(10, width - LABEL_W - 2)
    now = max([s[0] for s in tr[-1:]] + [s[0] for s in be[-1:]] + [0.0])
    if tr:
        t, goal, vel = tr[-1]
        lo = min(min(s[1] for s in tr), min(s[2] for s in tr))
        hi = max(max(s[1] for s in tr), max(s[2] for s in tr))
        rows.append(f"{'velocity':10}{vel:+7.2f} m/s".ljust(LABEL_W)
                    + sparkline(resample([(s[0], s[2]) for s in tr], spark_w, series.window, now),
                                spark_w, lo, hi, chars))
        rows.append(f"{'goal':10}{goal:+7.2f}".ljust(LABEL_W)
                    + sparkline(resample([(s[0], s[1]) for s in tr], spark_w, series.window, now),
                                spark_w, lo, hi, chars))
        rows.append(f"          scale [{lo:+.2f}, {hi:+.2f}] m/s, both rows")
    else:
        rows.append("velocity  waiting for transitions ...")
    rows.append("")
    if be:
        t, z, spread, probs = be[-1]
        for d in range(len(z)):
            vals = [(s[0], s[1][d]) for s in be if len(s[1]) > d]
            lo = min(v for _, v in vals)
            hi = max(v for _, v in vals)
            rows.append(f"{f'z[{d}]':10}{z[d]:+7.3f} +/- {spread[d]:.3f}".ljust(LABEL_W)
                        + sparkline(resample(vals, spark_w, series.window, now), spark_w, lo,
                                    hi, chars))
        truths = [(s[0], s[1]) for s in tr]
        if truths:
            truth = truths[-1][1]
            # Scaled to every task seen so far: a task's level means the same all along.
            lo, hi = series.truth_range()
            rows.append(f"{'true task':10}{truth:+7.3f}".ljust(LABEL_W)
                        + sparkline(resample(truths, spark_w, series.window, now), spark_w,
                                    lo, hi, chars))
        for k in range(len(probs)):
            rows.append(f"{f'q(y={k})':10}{probs[k]:6.3f}".ljust(LABEL_W)
                        + sparkline(resample([(s[0], s[3][k]) for s in be if len(s[3]) > k],
                                             spark_w, series.window, now),
                                    spark_w, 0.0, 1.0, chars))
    else:
        rows.append("belief    waiting for beliefs ...")
    return rows


def run_tty(series, ns, args):
    import curses
    chars = SPARK_UTF8 if "UTF-8" in (locale.getpreferredencoding(False) or "").upper() \
        else SPARK_ASCII

    def loop(scr):
        curses.curs_set(0)
        scr.nodelay(True)
        start = time.monotonic()
        while not rospy.is_shutdown():
            if args.duration and time.monotonic() - start > args.duration:
                return
            h, w = scr.getmaxyx()
            scr.erase()
            for y, row in enumerate(tty_rows(series, ns, w, chars)[:h]):
                try:
                    scr.addstr(y, 0, row[:w - 1])
                except curses.error:  # the last cell of a small terminal
                    pass
            scr.refresh()
            deadline = time.monotonic() + 1.0 / args.rate
            while time.monotonic() < deadline:
                if scr.getch() in (ord("q"), ord("Q")):
                    return
                time.sleep(0.02)

    locale.setlocale(locale.LC_ALL, "")
    curses.wrapper(loop)


# ---------------------------------------------------------------------------------------
# Window view

def legend_above(ax, handles):
    # Above the axes, not inside: a legend inside hid the lines where they ran along its
    # corner (a goal at the top of its range).
    ax.legend(handles, [h.get_label() for h in handles], loc="lower left",
              bbox_to_anchor=(0.0, 1.0), ncol=len(handles), fontsize=8, frameon=False)


def run_window(series, ns, args):
    if not os.environ.get("DISPLAY"):
        sys.exit("belief_monitor: no DISPLAY for the window; use --tty in a terminal "
                 "(or ssh -X)")
    import matplotlib
    matplotlib.use("TkAgg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    fig.subplots_adjust(top=0.86, hspace=0.45)
    fig.canvas.manager.set_window_title(f"cemrl belief monitor: {ns or '/'}")
    ax_z, ax_p, ax_v = axes
    ax_truth = ax_z.twinx()
    truth_line, = ax_truth.plot([], [], "k--", lw=1.2, label="true task parameter (right)")
    ax_truth.set_ylabel("true task parameter")
    ax_z.set_ylabel("z (most likely class)")
    ax_p.set_ylabel("q(y | context)")
    ax_p.set_ylim(-0.05, 1.05)
    goal_line, = ax_v.plot([], [], "k-", lw=2, label="goal")
    vel_line, = ax_v.plot([], [], "-", color="tab:orange", lw=1, label="forward velocity")
    ax_v.set_ylabel("m/s")
    ax_v.set_xlabel("time (s, the transitions' stamps)")
    legend_above(ax_v, [goal_line, vel_line])
    for ax in axes:
        ax.grid(alpha=0.3)
    z_lines, z_fills, p_lines = [], [], []

    title = fig.suptitle("waiting for transition and belief ...", fontsize=10)
    plt.show(block=False)
    start = time.monotonic()

    def autoscale(ax, ys, min_span, pad=0.1):
        # A minimum span: a constant goal or task would otherwise fill the axis with its
        # own line, and the noise of a steady velocity would look like wild swings.
        ys = [y for y in ys if not math.isnan(y)]
        if ys:
            lo, hi = min(ys), max(ys)
            m = (hi - lo) * pad
            if hi - lo + 2 * m < min_span:
                m = (min_span - (hi - lo)) / 2
            ax.set_ylim(lo - m, hi + m)

    while not rospy.is_shutdown() and plt.fignum_exists(fig.number):
        if args.duration and time.monotonic() - start > args.duration:
            break
        tr, be, last_tr, last_be, n_tr, n_be, r_tr, r_be, _, _ = series.snapshot()
        now = max([s[0] for s in tr[-1:]] + [s[0] for s in be[-1:]] + [0.0])
        if tr:
            ts = [s[0] for s in tr]
            goal_line.set_data(ts, [s[1] for s in tr])
            vel_line.set_data(ts, [s[2] for s in tr])
            autoscale(ax_v, [s[1] for s in tr] + [s[2] for s in tr], 1.0)
        if be:
            ts = [s[0] for s in be]
            dims = len(be[-1][1])
            while len(z_lines) < dims:  # D is known from the first belief
                line, = ax_z.plot([], [], lw=1.2, label=f"z[{len(z_lines)}] +/- 2 sd")
                z_lines.append(line)
                z_fills.append(None)
                legend_above(ax_z, z_lines + [truth_line])
            ys = []
            for d in range(dims):
                rows = [s for s in be if len(s[1]) > d]
                mean = [s[1][d] for s in rows]
                lo = [s[1][d] - s[2][d] for s in rows]
                hi = [s[1][d] + s[2][d] for s in rows]
                z_lines[d].set_data([s[0] for s in rows], mean)
                if z_fills[d] is not None:
                    z_fills[d].remove()
                z_fills[d] = ax_z.fill_between([s[0] for s in rows], lo, hi, alpha=0.25,
                                               color=z_lines[d].get_color(), lw=0)
                ys += lo + hi
            autoscale(ax_z, ys, 0.2)
            truth_line.set_data([s[0] for s in tr], [s[1] for s in tr])
            # Over every task seen so far, not the window's: the axis stays put while the
            # robot runs one task, and z's move at a task change is seen against it.
            autoscale(ax_truth, series.truth_range(), 1.0)
            k_count = len(be[-1][3])
            while len(p_lines) < k_count:
                line, = ax_p.plot([], [], lw=1.2, label=f"q(y={len(p_lines)})")
                p_lines.append(line)
                legend_above(ax_p, p_lines)
            for k in range(k_count):
                rows = [s for s in be if len(s[3]) > k]
                p_lines[k].set_data([s[0] for s in rows], [s[3][k] for s in rows])
        ax_v.set_xlim(now - series.window, now + 0.02 * series.window)
        state = waiting_text(series, n_tr, n_be) or \
            task_text(last_tr) + "   " + belief_text(last_be)
        title.set_text(f"ns {ns or '/'}   {state}\n"
                       f"transitions {n_tr} ({r_tr:.1f}/s)   beliefs {n_be} ({r_be:.1f}/s)")
        plt.pause(1.0 / args.rate)
    plt.close("all")


def main():
    argv = rospy.myargv(argv=sys.argv)[1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[2:]))
    ap.add_argument("--ns", default="",
                    help="namespace of the graph (as its launch file's ns:=); empty: this "
                         "node's namespace")
    ap.add_argument("--tty", action="store_true", help="text view in the terminal (curses)")
    ap.add_argument("--window", type=float, default=30.0, help="seconds shown (default 30)")
    ap.add_argument("--rate", type=float, default=4.0, help="redraws per second (default 4)")
    ap.add_argument("--duration", type=float, default=0.0,
                    help="quit after this many seconds (0: run until closed)")
    ap.add_argument("--transition-topic", default="transition")
    ap.add_argument("--belief-topic", default="belief")
    args = ap.parse_args(argv)
    if args.window <= 0 or args.rate <= 0:
        ap.error("--window and --rate must be positive")

    def name(topic):
        # Relative names stay relative (they resolve in the node's namespace); --ns
        # prefixes them. An absolute topic is taken as given.
        if topic.startswith("/") or not args.ns:
            return topic
        return args.ns.strip("/") + "/" + topic if args.ns.strip("/") else "/" + topic

    # disable_signals: Ctrl-C must end curses cleanly (the terminal restored), not kill
    # the process from rospy's handler in the middle of a redraw.
    rospy.init_node("belief_monitor", anonymous=True, disable_signals=True)
    series = Series(args.window)
    t_topic, b_topic = rospy.resolve_name(name(args.transition_topic)), \
        rospy.resolve_name(name(args.belief_topic))
    series.topics = (t_topic, b_topic)
    rospy.Subscriber(t_topic, Transition, series.on_transition, queue_size=200)
    rospy.Subscriber(b_topic, TaskBelief, series.on_belief, queue_size=200)
    ns = args.ns or rospy.get_namespace()
    try:
        if args.tty:
            run_tty(series, ns, args)
        else:
            run_window(series, ns, args)
    except KeyboardInterrupt:
        pass
    finally:
        rospy.signal_shutdown("belief_monitor closed")
    if series.n_tr == 0:
        # Said after the view is gone (curses cleared the screen): why it stayed empty.
        print(f"belief_monitor: no message on {t_topic} (is the graph running, in that "
              "namespace?)", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
