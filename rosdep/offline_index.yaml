# An empty rosdistro index, for `rosdep update` without network (docs/packaging.md):
# rosdep update always reads a rosdistro index (ROSDISTRO_INDEX_URL, by default on
# github.com) to learn the distributions' package lists; Debian's ROS has no distribution
# there, and without this file the update aborts before writing its cache.
%YAML 1.1
---
type: index
version: 4
distributions: {}
