"""A roscore of one's own: 127.0.0.1 at a free port, ROS_HOME in a temporary
folder, each process started in its own session and stopped by its process id
(never by name). Used by test_node.py and scripts/bench_ros.py.

    with Master() as m:
        node = m.start([node_binary, "cloud_in:=/cloud"], "node.log")
"""
import os
import signal
import socket
import subprocess
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Master:
    def __init__(self):
        self.tmp = tempfile.mkdtemp(prefix="geograsp-ros-")
        self.port = free_port()
        self.uri = "http://127.0.0.1:%d" % self.port
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_IP="127.0.0.1", ROS_HOME=self.tmp,
                        ROS_LOG_DIR=os.path.join(self.tmp, "log"))
        self.started = []

    def start(self, cmd, log, env=None):
        p = subprocess.Popen(cmd, env=dict(self.env, **(env or {})), stdout=open(os.path.join(self.tmp, log), "w"),
                             stderr=subprocess.STDOUT, start_new_session=True)
        self.started.append(p)
        return p

    def log(self, name):
        with open(os.path.join(self.tmp, name)) as f:
            return f.read()

    def __enter__(self):
        # This process talks to it too (rospy reads these at init_node).
        os.environ.update({k: self.env[k] for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR")})
        core = self.start(["roscore", "-p", str(self.port)], "roscore.log")
        import rosgraph
        deadline = time.time() + 30
        while not rosgraph.is_master_online(self.uri):
            if time.time() > deadline or core.poll() is not None:
                self.stop()
                raise RuntimeError("roscore did not come up:\n" + self.log("roscore.log"))
            time.sleep(0.2)
        return self

    def stop(self):
        for p in reversed(self.started):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)  # its own session: its process group is its id
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()

    def __exit__(self, *exc):
        self.stop()
        return False
