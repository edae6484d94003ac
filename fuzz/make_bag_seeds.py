#!/usr/bin/python3
"""Writes the seed corpora of the bag fuzzers with others' code.

The MCAP seeds come from @mcap/core (tests/bag/fixtures/write_mcap.js), the
rosbag2 sqlite3 seeds from Python's sqlite3 holding CDR from
@foxglove/rosmsg2-serialization (write_cdr.js + write_ros2_sqlite.py), the
ROS 1 seeds from Debian's python3-rosbag (write_ros1.py), the decoder seeds
from the CDR and ROS 1 payloads of those files. Run from the repository root
after scripts/setup: /usr/bin/python3 fuzz/make_bag_seeds.py (Debian's
interpreter: python3-rosbag is installed for it)
"""
import base64
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIXTURES = os.path.join(ROOT, 'tests', 'bag', 'fixtures')
CORPUS = os.path.join(ROOT, 'fuzz', 'corpus')

SEP = '=' * 80 + '\n'


def vendor_definition(ros2):
    header = 'std_msgs/Header header\n' if ros2 else 'Header header\n'
    text = (header + 'DriverState[] drivers\nfloat32 bus_voltage_v\n' + SEP +
            'MSG: acme_msgs/DriverState\nstring name\nint64 measured_travel\n'
            'uint16 encoder_raw\nbool fault\n' + SEP)
    if ros2:
        return (text + 'MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\n'
                'string frame_id\n' + SEP +
                'MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n')
    return text + 'MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n'


def spec(ros2, wheels=6):
    def stamp(t):
        s, n = divmod(t, 10**9)
        return {'sec': s, 'nanosec': n} if ros2 else {'secs': s, 'nsecs': n}

    def header(t, frame):
        h = {'stamp': stamp(t), 'frame_id': frame}
        if not ros2:
            h['seq'] = 0
        return h

    topics = [{'topic': '/joint_states', 'type': 'sensor_msgs/JointState'},
              {'topic': '/mocap/pose', 'type': 'geometry_msgs/PoseStamped'},
              {'topic': '/drivers', 'type': 'acme_msgs/DriverStates',
               'definition': vendor_definition(ros2)}]
    messages = []
    t0 = 1700000000 * 10**9
    for k in range(wheels):
        t = t0 + k * 20000000
        messages.append({'topic': '/joint_states', 'log_time_ns': str(t + 500),
                         'value': {'header': header(t, 'base_link'),
                                   'name': ['left_wheel_joint',
                                            'right_wheel_joint'],
                                   'position': [0.01 * k, -0.02 * k],
                                   'velocity': [], 'effort': []}})
        ticks = str(1000 + k) if ros2 else 1000 + k
        messages.append({'topic': '/drivers', 'log_time_ns': str(t + 600),
                         'value': {'header': header(t, ''),
                                   'drivers': [{'name': 'left',
                                                'measured_travel': ticks,
                                                'encoder_raw': 65530 + k,
                                                'fault': False}],
                                   'bus_voltage_v': 24.5}})
        messages.append({'topic': '/mocap/pose', 'log_time_ns': str(t + 900),
                         'value': {'header': header(t, 'world'),
                                   'pose': {'position': {'x': 0.1 * k, 'y': 0.0,
                                                         'z': 0.0},
                                            'orientation': {'x': 0.0, 'y': 0.0,
                                                            'z': 0.0, 'w': 1.0}}}})
    return {'topics': topics, 'messages': messages}


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def reset(name):
    path = os.path.join(CORPUS, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def main():
    node = shutil.which('node') or shutil.which('nodejs')
    tmp = tempfile.mkdtemp(prefix='odocal-seeds-')
    try:
        ros2 = os.path.join(tmp, 'ros2.json')
        ros1 = os.path.join(tmp, 'ros1.json')
        json.dump(spec(True), open(ros2, 'w'))
        json.dump(spec(False), open(ros1, 'w'))
        mcap = reset('mcap_fuzzer')
        for options in (['--compression=none'], ['--compression=lz4'],
                        ['--compression=zstd', '--chunk-size=600'],
                        ['--no-chunks']):
            name = '_'.join(o.strip('-').replace('=', '-') for o in options)
            run(node, os.path.join(FIXTURES, 'write_mcap.js'), ros2,
                os.path.join(mcap, name + '.mcap'), *options)
        cdr = os.path.join(tmp, 'cdr.json')
        run(node, os.path.join(FIXTURES, 'write_cdr.js'), ros2, cdr)
        db3 = reset('sqlite_fuzzer')
        for schema in ('jazzy', 'humble'):
            out = os.path.join(tmp, schema)
            run(sys.executable, os.path.join(FIXTURES, 'write_ros2_sqlite.py'),
                cdr, out, '--schema=' + schema, '--node=' + node)
            for name in os.listdir(out):
                if name.endswith('.db3'):
                    # VACUUM: the smallest file holding the same rows.
                    db = sqlite3.connect(os.path.join(out, name))
                    db.execute('VACUUM')
                    db.close()
                    shutil.copy(os.path.join(out, name),
                                os.path.join(db3, schema + '.db3'))
        bag = reset('ros1_fuzzer')
        for compression in ('none', 'bz2', 'lz4'):
            run(sys.executable, os.path.join(FIXTURES, 'write_ros1.py'), ros1,
                os.path.join(bag, compression + '.bag'),
                '--compression=' + compression)
        # Decoder seeds: 1 byte dialect (0 CDR, 1 ROS 1), the type name, a
        # newline, the definition, a NUL, the serialized message; from the
        # CDR writer's payloads.
        decoder = reset('decoder_fuzzer')
        payloads = json.load(open(cdr))
        definitions = {t['type']: t.get('definition', '')
                       for t in payloads['topics']}
        seen = set()
        for m in payloads['messages']:
            topic = next(t for t in payloads['topics']
                         if t['topic'] == m['topic'])
            if topic['topic'] in seen:
                continue
            seen.add(topic['topic'])
            data = base64.b64decode(m['data'])
            with open(os.path.join(decoder, topic['topic'].strip('/').replace('/', '_') +
                                   '.cdr'), 'wb') as f:
                f.write(b'\0' + topic['type'].encode() + b'\n' +
                        definitions[topic['type']].encode() + b'\0' + data)
        # ROS 1 payloads as python3-rosbag stored them, with the definition
        # text the bag carries.
        import rosbag
        seen = set()
        with rosbag.Bag(os.path.join(bag, 'none.bag')) as b:
            for topic, raw, _ in b.read_messages(raw=True):
                if topic in seen:
                    continue
                seen.add(topic)
                definition = raw[4]._full_text
                with open(os.path.join(decoder, topic.strip('/').replace(
                        '/', '_') + '.ros1'), 'wb') as f:
                    f.write(b'\1' + raw[0].encode() + b'\n' +
                            definition.encode() + b'\0' + raw[1])
    finally:
        shutil.rmtree(tmp)


if __name__ == '__main__':
    main()
