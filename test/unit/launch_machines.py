#!/usr/bin/python3
"""launch_machines.py FILE [ARG:=VALUE ...]: every node roslaunch would start for FILE, one
line each: `<namespace><name> <machine address> <ssh port>` (test_machines reads it)."""
import sys

import roslaunch.config

config = roslaunch.config.load_config_default([(sys.argv[1], sys.argv[2:])], None)
for node in config.nodes:
    print("%s%s %s %s" % (node.namespace, node.name, node.machine.address, node.machine.ssh_port))
