#!/usr/bin/python3
"""Sessions as a user runs them: roslaunch a short force measurement and a finishing session,
check their bags (every documented topic, sim-time stamps, tf of every frame), that the offline
runner and the offline predictor give the same results, that a replay regenerates the markers,
that the simulator's pause, step and stop services hold, advance and end a running session, and
that Ctrl-C during a session leaves a bag that opens, and that the diagnosis's markers and plots
show what a report found."""
import csv
import glob
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

ROOT = pathlib.Path(__file__).resolve().parent.parent
DEVEL = pathlib.Path(os.environ.get("VF_DEVEL_LIB", ROOT / "build/devel/lib/virtual_finishing"))
SHORT = ["media_mass:=1", "spin_up:=0.2", "sensor_position:=[0.1, 0.0, 0.08]"]
SENSOR_TOPICS = ["/clock", "/tf", "/dem/layout", "/dem/media", "/dem/contacts", "/dem/surface_load",
                 "/sensor/samples", "/sensor/contacts", "/sensor/summary"]
FINISHING_TOPICS = ["/clock", "/tf", "/dem/layout", "/dem/media", "/dem/contacts", "/predictor/maps"]


def roslaunch(args, timeout=600):
    return subprocess.run(["roslaunch", "virtual_finishing"] + args, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, timeout=timeout, text=True)


def session_bag(folder, name):
    bags = glob.glob(os.path.join(folder, name + "_*.bag"))
    assert len(bags) == 1, "expected one %s bag in %s, found %s" % (name, folder, os.listdir(folder))
    return bags[0]


def check_bag(test, path, topics, frames):
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        for t in topics:
            test.assertIn(t, info, "%s: topic %s missing" % (path, t))
            test.assertGreater(info[t].message_count, 0, "%s: %s is empty" % (path, t))
        clocks = [m.clock.to_sec() for _, m, _ in bag.read_messages(topics=["/clock"])]
        test.assertEqual(clocks, sorted(clocks), "/clock runs backwards")
        test.assertLess(clocks[-1], 1e5, "/clock is not simulated time")
        for topic in topics:
            if topic in ("/clock", "/tf", "/dem/layout"):
                continue
            stamps = [m.header.stamp.to_sec() for _, m, _ in bag.read_messages(topics=[topic])]
            test.assertEqual(stamps, sorted(stamps), "%s: stamps run backwards" % topic)
            test.assertGreaterEqual(stamps[0], 0.0)
            test.assertLessEqual(stamps[-1], clocks[-1] + 0.05, "%s: stamp beyond the simulated end" % topic)
        seen = set()
        for _, m, _ in bag.read_messages(topics=["/tf"]):
            for tf in m.transforms:
                test.assertEqual(tf.header.frame_id, "world")
                test.assertLessEqual(tf.header.stamp.to_sec(), clocks[-1] + 1e-6)
                seen.add(tf.child_frame_id)
        test.assertTrue(set(frames) <= seen, "tf frames %s, expected %s" % (sorted(seen), frames))


def settled_clock(clock, quiet=0.5, timeout=30.0):
    """The last /clock once no new one has come for `quiet` s (the messages queued before a pause
    drain first)."""
    deadline = time.time() + timeout
    while time.time() < deadline and not clock:
        time.sleep(0.05)
    assert clock, "no /clock message"
    count = len(clock)
    while time.time() < deadline:
        time.sleep(quiet)
        if len(clock) == count:
            break
        count = len(clock)
    return clock[-1]


def start_measuring_session(out, log, extra=()):
    """roslaunches a short force measurement (two of 5 s) into `out` and returns it once the sensor
    is in and measuring (its sensor.log exists), or stopped after 300 s if it never gets there."""
    session = subprocess.Popen(["roslaunch", "virtual_finishing", "force_measurement.launch",
                                "measurement_duration:=5", "repetitions:=2", "out:=" + out] + list(extra) + SHORT,
                               stdout=log, stderr=subprocess.STDOUT)
    deadline = time.time() + 300
    while time.time() < deadline and not os.path.exists(os.path.join(out, "sensor.log")):
        time.sleep(0.5)
    if not os.path.exists(os.path.join(out, "sensor.log")):
        end_session(session)
        raise AssertionError("the sensor never started measuring")
    return session


def end_session(session):
    """Stops a roslaunch still running (a failed test), by Ctrl-C and then by force."""
    if session.poll() is not None:
        return
    session.send_signal(signal.SIGINT)
    try:
        session.wait(timeout=60)
    except subprocess.TimeoutExpired:
        session.kill()
        session.wait()


class Sessions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="vf_sessions_")

    def test_force_measurement_session_and_offline_runner_agree(self):
        out = os.path.join(self.tmp, "force")
        r = roslaunch(["force_measurement.launch", "measurement_duration:=0.2", "repetitions:=2",
                       "out:=" + out] + SHORT)
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        bag = session_bag(out, "force_measurement")
        check_bag(self, bag, SENSOR_TOPICS, ["disc", "sensor"])
        with rosbag.Bag(bag) as b:
            summaries = [m for _, m, _ in b.read_messages(topics=["/sensor/summary"])]
        self.assertEqual([s.measurement for s in summaries], [1, 2])
        self.assertTrue(summaries[-1].complete)
        # The same session offline, in one process: the same sensor log and summaries.
        offline = os.path.join(self.tmp, "force_offline")
        cmd = [str(DEVEL / "vf_run"), str(ROOT / "config/experiments/machine_sensor.yaml"), "--out", offline,
               "--set", "machine.media_mass=1", "--set", "machine.spin_up_time=0.2", "--set", "machine.duration=0.4",
               "--set", "machine.workpieces.0.position=[0.1, 0.0, 0.08]",
               "--sensor-set", "sensor.measurement_duration_s=0.2", "--sensor-set", "sensor.repetitions=2"]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        live_rows = list(csv.reader(open(os.path.join(out, "sensor_summary.csv"))))
        offline_rows = list(csv.reader(open(os.path.join(offline, "sensor_summary.csv"))))
        self.assertEqual(live_rows, offline_rows)
        self.assertEqual(open(os.path.join(out, "sensor.log"), "rb").read(),
                         open(os.path.join(offline, "sensor.log"), "rb").read())
        # The SD-card log, imported as a real device's would be, gives the session's summaries.
        imported = os.path.join(self.tmp, "imported.bag")
        r = subprocess.run([str(DEVEL / "vf_import_sensor_log"), os.path.join(out, "sensor.log"), "--out", imported,
                            "--sensor-set", "sensor.measurement_duration_s=0.2", "--sensor-set", "sensor.repetitions=2"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout)
        with rosbag.Bag(imported) as b:
            again = [m for _, m, _ in b.read_messages(topics=["/sensor/summary"])]
            self.assertGreater(b.get_message_count("/sensor/samples"), 0)
        self.assertEqual([(s.contacts, s.mean_force) for s in again], [(s.contacts, s.mean_force) for s in summaries])

    def test_finishing_session_and_offline_predictor_agree(self):
        out = os.path.join(self.tmp, "finishing")
        r = roslaunch(["finishing.launch", "workpiece:=A", "media_mass:=1", "spin_up:=0.2", "duration:=0.4",
                       "position:=[0.1, 0.0, 0.08]", "out:=" + out])
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        bag = session_bag(out, "finishing_A")
        check_bag(self, bag, FINISHING_TOPICS, ["disc", "workpiece_0"])
        with rosbag.Bag(bag) as b:
            maps = [m for _, m, _ in b.read_messages(topics=["/predictor/maps"])]
        work = [v for l in maps[-1].layers if l.name == "work" for v in l.values]
        self.assertEqual(maps[-1].columns * maps[-1].rows, 400)
        self.assertGreater(sum(work), 0.0, "no contact work on the measured face")
        self.assertTrue(os.path.exists(os.path.join(out, "profile_workpiece_0.csv")))
        r = subprocess.run([str(DEVEL / "vf_predict_bag"), bag, "--out", os.path.join(self.tmp, "predicted"),
                            "--compare"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout)
        Sessions.finishing_bag = bag

    def test_replay_regenerates_markers(self):
        if not hasattr(Sessions, "finishing_bag"):
            self.test_finishing_session_and_offline_predictor_agree()
        got = {}

        def keep(topic):
            return lambda m: got.setdefault(topic, []).append(m)

        subs = [rospy.Subscriber(t, MarkerArray, keep(t)) for t in ("/markers", "/markers/scene", "/markers/maps")]
        replay = subprocess.Popen(["roslaunch", "virtual_finishing", "replay.launch", "bag:=" + Sessions.finishing_bag,
                                   "rviz:=false", "rate:=5"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        try:
            replay.wait(timeout=120)
        finally:
            if replay.poll() is None:
                replay.send_signal(signal.SIGINT)
                replay.wait(timeout=30)
        for s in subs:
            s.unregister()
        for topic in ("/markers", "/markers/scene", "/markers/maps"):
            self.assertIn(topic, got, "no %s during the replay" % topic)
        media = [m for a in got["/markers"] for m in a.markers if m.ns == "media"]
        self.assertTrue(media, "no media markers")
        self.assertGreater(max(len(m.points) for m in media), 700, "media list marker lacks bodies")
        scene = {m.ns for a in got["/markers/scene"] for m in a.markers}
        self.assertTrue({"machine", "pieces"} <= scene, scene)
        cells = [m for a in got["/markers/maps"] for m in a.markers if m.ns.startswith("dRa/workpiece_0")]
        self.assertTrue(cells and len(cells[-1].points) == 400, "dRa map markers missing")

    def test_diagnosis_markers_show_the_located_regions(self):
        regions = os.path.join(self.tmp, "regions.yaml")
        with open(regions, "w") as f:
            f.write('diagnosis:\n  best: "fluid_abrasion"\n  face_width: 0.02\n  findings: ["a finding"]\n  regions:\n')
            for k in range(10):  # ten 2 mm intervals; the first two beyond the uncertainty
                f.write('    - {setting: "RS 11 G 140", observable: dra, part: roughness, x_lo: %g, x_hi: %g, '
                        'recorded: 40, simulated: 30, z: %g, z_after: 0.1, significant: %s}\n'
                        % (0.002 * k, 0.002 * (k + 1), 6.0 if k < 2 else 0.5, "true" if k < 2 else "false"))
            f.write('    - {setting: "RS 11 G 140", observable: event_rate, part: force, x_lo: 0, x_hi: 0, '
                    'recorded: 20, simulated: 12, z: 4, z_after: 0.5, significant: true}\n')
            f.write('    - {setting: "RS 11 G 160", observable: dra, part: roughness, x_lo: 0, x_hi: 0.002, '
                    'recorded: 40, simulated: 30, z: 6, z_after: 0.1, significant: true}\n')
        got = []
        sub = rospy.Subscriber("/diagnosis/markers", MarkerArray, got.append)
        node = subprocess.Popen(["roslaunch", "virtual_finishing", "diagnosis.launch", "regions:=" + regions, "rviz:=false"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        try:
            deadline = time.time() + 60
            while time.time() < deadline and not got:
                time.sleep(0.2)
        finally:
            node.send_signal(signal.SIGINT)
            node.wait(timeout=30)
            sub.unregister()
        self.assertTrue(got, "no /diagnosis/markers")
        markers = got[-1].markers
        strips = [m for m in markers if m.ns == "diagnosis/face"]
        self.assertEqual(len(strips), 10, "one strip per dRa interval of the first setting")
        self.assertTrue(all(m.header.frame_id == "workpiece_0" for m in strips))
        opaque = [m for m in strips if m.color.a > 0.9]
        self.assertEqual(len(opaque), 2, "the located intervals stand out")
        self.assertTrue(all(m.pose.position.x < -0.005 for m in opaque), "located at x_w = 0..4 mm")
        text = {m.ns: m.text for m in markers if m.type == m.TEXT_VIEW_FACING}
        self.assertIn("fluid_abrasion", text.get("diagnosis/verdict", ""))
        self.assertIn("event_rate", text.get("diagnosis/force", ""))
        # A broken regions file is refused by name.
        with open(regions, "w") as f:
            f.write("diagnosis: {best: x}\n")
        r = roslaunch(["diagnosis.launch", "regions:=" + regions, "rviz:=false"], timeout=60)
        self.assertIn("face_width", r.stdout)

    def test_diagnosis_plots_rank_best_first_and_mark_what_was_not_named(self):
        report = {"best": "hertz", "turned_down": ["media_wear"], "observables": [],
                  "ranking": [{"label": label, "delta_bic": d, "parameters": 3, "values": [], **extra}
                              for label, d, extra in [("baseline", 0.0, {}), ("hertz", 12.0, {}),
                                                      ("media_wear", 19.5, {}),
                                                      ("rolling_resistance", 4.0, {"screened": True})]]}
        path = os.path.join(self.tmp, "plot_report.json")
        with open(path, "w") as f:
            json.dump(report, f)
        r = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts/plot_diagnosis.py"), path], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertTrue(os.path.getsize(os.path.join(self.tmp, "ranking.png")) > 0)
        # The figure itself: drawn by the same function, kept instead of saved.
        sys.path.insert(0, str(ROOT / "scripts"))
        import plot_diagnosis
        kept, save = [], plot_diagnosis.save
        plot_diagnosis.save = lambda fig, _: kept.append(fig)
        try:
            plot_diagnosis.plot_ranking(report["ranking"], "hertz", set(report["turned_down"]), "unused.png")
        finally:
            plot_diagnosis.save = save
        ax = kept[0].axes[0]
        rows = sorted(zip(ax.get_yticks(), [t.get_text() for t in ax.get_yticklabels()]))
        top_down = [label for _, label in sorted(rows, key=lambda row: ax.transData.transform((0, row[0]))[1], reverse=True)]
        self.assertEqual(top_down, ["media_wear", "hertz", "rolling_resistance", "baseline"])
        hatched = {label for (y, label), bar in zip(sorted(rows), sorted(ax.patches, key=lambda p: p.get_y()))
                   if bar.get_hatch()}
        self.assertEqual(hatched, {"media_wear"})
        notes = " ".join(t.get_text() for t in ax.texts)
        self.assertEqual(notes.count("(not named)"), 1)
        self.assertEqual(notes.count("(interpolated)"), 1)
        plot_diagnosis.plt.close(kept[0])

    def test_pause_step_and_stop_control_the_simulator(self):
        out = os.path.join(self.tmp, "controlled")
        os.makedirs(out)
        clock = []
        sub = rospy.Subscriber("/clock", Clock, lambda m: clock.append(m.clock.to_sec()))
        with open(os.path.join(self.tmp, "controlled.log"), "w") as log:
            session = start_measuring_session(out, log, ["record:=false"])  # in the turning phase
            try:
                pause = rospy.ServiceProxy("/dem_simulator/pause", SetBool)
                step = rospy.ServiceProxy("/dem_simulator/step", Trigger)
                stop = rospy.ServiceProxy("/dem_simulator/stop", Trigger)
                self.assertTrue(pause(True).success)
                held = settled_clock(clock)
                time.sleep(2.0)
                self.assertEqual(clock[-1], held, "the clock ran on while paused")
                self.assertTrue(step().success)
                stepped = settled_clock(clock)
                self.assertGreater(stepped, held, "a step did not advance the simulation")
                self.assertLess(stepped, held + 0.05, "a step ran further than one media frame (0.02 s)")
                self.assertTrue(stop().success)  # while paused: the run ends at this frame
                session.wait(timeout=120)
            finally:
                end_session(session)
                sub.unregister()
        with open(os.path.join(out, "summary.txt")) as f:
            summary = f.read()
        self.assertIn("stopped on request", summary)
        self.assertIn("after the drop", summary)

    def test_ctrl_c_leaves_a_readable_bag(self):
        out = os.path.join(self.tmp, "interrupted")
        with open(os.path.join(self.tmp, "interrupted.log"), "w") as log:
            # Once the sensor's samples are being recorded, press Ctrl-C.
            session = start_measuring_session(out, log)
            try:
                time.sleep(3.0)
                session.send_signal(signal.SIGINT)
                session.wait(timeout=120)
            finally:
                end_session(session)
        bag = session_bag(out, "force_measurement")
        with rosbag.Bag(bag) as b:
            info = b.get_type_and_topic_info().topics
            for t in ("/clock", "/dem/media", "/dem/surface_load", "/sensor/samples"):
                self.assertIn(t, info)
            end = b.get_end_time()
        self.assertLess(end, 0.2 + 0.5 + 2 * 5.0, "the session ran to its end: Ctrl-C came too late")
        # The simulator ended its run at the next frame and wrote the summary of the time it ran.
        with open(os.path.join(out, "summary.txt")) as f:
            self.assertIn("stopped on request", f.read())

    def test_unstable_run_keeps_its_bag_and_summary(self):
        # A speed limit the pour of 1 kg stays under and the media the disc throws pass (at 0.34 s):
        # the simulator stops unstable, and the session ends with a bag that opens and the summary
        # of the time run, which says why it stopped.
        out = os.path.join(self.tmp, "unstable")
        r = roslaunch(["session.launch", "name:=unstable", "out:=" + out,
                       "config:=" + str(ROOT / "config/experiments/machine_sensor.yaml"),
                       "set:=['machine.media_mass=1', 'machine.spin_up_time=0.2', 'machine.duration=1.0',"
                       " 'machine.workpieces.0.position=[0.1, 0.0, 0.08]', 'dem_overrides.max_speed=2']"])
        self.assertIn("(limit dem.max_speed = 2 m/s)", r.stdout, r.stdout[-3000:])
        self.assertIn("the results cover the time run until then", r.stdout)
        with rosbag.Bag(session_bag(out, "unstable")) as b:
            self.assertGreater(b.get_message_count("/dem/media"), 0)
            end = b.get_end_time()
        with open(os.path.join(out, "summary.txt")) as f:
            summary = f.read()
        self.assertRegex(summary, r"(?m)^stopped_unstable +1$")
        self.assertIn("(limit dem.max_speed = 2 m/s)", summary)
        self.assertLess(end, 1.0, "the run went on to its end")


if __name__ == "__main__":
    rospy.init_node("test_sessions", anonymous=True)
    rostest.rosrun("virtual_finishing", "sessions", Sessions)
