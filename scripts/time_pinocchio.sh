#!/usr/bin/env bash
# Builds scripts/time_pinocchio.cpp against the Pinocchio of the `pin` wheel
# (pip install pin cmeel-eigen cmeel-urdfdom-headers) and times crba, nonLinearEffects and rnea on
# the shipped robots. Not part of CI: run by hand next to `cargo bench --bench urdf`.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix="$(python3 -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix"
out="$(mktemp -d)"
g++ -O3 -DNDEBUG -std=c++17 \
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
  -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
  -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 scripts/time_pinocchio.cpp -o "$out/time_pinocchio" \
  -I"$prefix/include" -I"$prefix/include/eigen3" -I"$prefix/include/urdfdom_headers" -L"$prefix/lib" \
  -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -lconsole_bridge -ltinyxml2 \
  -Wl,-rpath,"$prefix/lib"
"$out/time_pinocchio" robots/ur5.urdf robots/panda.urdf robots/kinova.urdf robots/xarm7.urdf robots/z1.urdf
rm -rf "$out"
