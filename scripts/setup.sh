#!/usr/bin/env bash
# Installs every Debian 12 package PushView needs. Idempotent, non-interactive.
# Usage: sudo scripts/setup.sh   (root is required for apt-get)
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev libeigen3-dev libpng-dev libjpeg-dev   # src/dataset decodes PNG and JPEG with its own handlers
  libvtk9-dev libosmesa6-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libtbb-dev
  catch2 libbenchmark-dev
  libtorch-dev
  chromium fonts-dejavu-core
  python3                      # the CLI end-to-end tests write their PNG fixtures with it
  # point clouds: the RANSAC line baseline (PCL pulls MPI through VTK, see CMakeLists.txt)
  libpcl-dev libopenmpi-dev
  # arm: KDL kinematics and the URDF parser
  liborocos-kdl-dev libkdl-parser-dev liburdf-dev
  # ROS 1 backend and trial bags
  libroscpp-dev librosbag-storage-dev libsensor-msgs-dev libtrajectory-msgs-dev
  libvisualization-msgs-dev libgeometry-msgs-dev libstd-msgs-dev libtf2-msgs-dev
  libpcl-conversions-dev ros-core python3-rosbag python3-rospy
  python3-sensor-msgs python3-trajectory-msgs python3-std-msgs
  # scale-out: a one-node Slurm cluster in the tests; fuzzing and sanitizers
  slurmctld slurmd slurm-client munge
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
