"""Build step of the pip-installable client (pyproject.toml holds the metadata):
the version is the project's, read from the top-level CMakeLists.txt, and the
cdr.v1 stubs (cdr_pb2.py, cdr_pb2.pyi, cdr_pb2_grpc.py) are generated from
proto/cdr/v1/cdr.proto into the build, as clients/python/CMakeLists.txt does
for the build tree. Needs protoc and grpc_python_plugin on PATH (Debian
protobuf-compiler, protobuf-compiler-grpc); CDR_SOURCE_DIR names the checkout
when this folder is built away from it."""
import os
import re
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("CDR_SOURCE_DIR") or os.path.normpath(os.path.join(HERE, "..", ".."))
PROTO_ROOT = os.path.join(SOURCE, "proto")
PROTO = os.path.join(PROTO_ROOT, "cdr", "v1", "cdr.proto")


def project_version() -> str:
    with open(os.path.join(SOURCE, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(\s*cdr\s+VERSION\s+([0-9][0-9.]*)", f.read())
    if not m:
        raise SystemExit(f"{SOURCE}/CMakeLists.txt: no project(cdr VERSION ...)")
    return m.group(1)


class BuildWithStubs(build_py):
    """build_py, plus the generated cdr.v1 modules (namespace packages, as in the
    build tree)."""

    def run(self):
        super().run()
        plugin = shutil.which("grpc_python_plugin")
        protoc = shutil.which("protoc")
        if not plugin or not protoc:
            raise SystemExit("protoc and grpc_python_plugin must be on PATH "
                             "(apt-get install protobuf-compiler protobuf-compiler-grpc)")
        out = self.build_lib
        subprocess.run([protoc, "-I", PROTO_ROOT, f"--python_out={out}", f"--pyi_out={out}",
                        f"--grpc_python_out={out}", f"--plugin=protoc-gen-grpc_python={plugin}",
                        PROTO], check=True)


setup(version=project_version(), cmdclass={"build_py": BuildWithStubs})
