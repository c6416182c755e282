# buf (https://buf.build) configuration of cdr's wire schema: lint with the
# STANDARD rules (formerly DEFAULT) and breaking-change detection (FILE rules: wire, JSON and
# generated-code compatibility) against the frozen v1 image. No lint
# exceptions. Run: scripts/check-proto.sh (buf pinned in tools/buf).
version: v2
modules:
  - path: proto
lint:
  use:
    - STANDARD  # what older buf releases called DEFAULT
breaking:
  use:
    - FILE
