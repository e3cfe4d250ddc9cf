#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Runs a test program in a network namespace of its own with only the loopback
# interface, up: nothing it binds or sends can reach or disturb the host's network.
exec unshare -rn sh -c 'ip link set lo up && exec "$@"' netns_run "$@"
