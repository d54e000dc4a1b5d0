# The empty ROS 1 distribution offline_index.yaml names (relative to the index).
%YAML 1.1
---
release_platforms:
  debian: [bookworm]
repositories: {}
type: distribution
version: 2
