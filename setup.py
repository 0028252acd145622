"""Builds the wingman._wingman extension with the project's CMake build (pyproject.toml
holds the package's metadata). WINGMAN_BUILD_DIR names the CMake build folder to use
(default: build/, which scripts/build.sh makes), so an installed package is the build
the tests ran on."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("WINGMAN_BUILD_DIR", SOURCE / "build")).resolve()
        # the interpreter that installs is the one the extension is built for
        # (CMakeLists.txt's default is Debian's /usr/bin/python3: named only when it is another)
        python = os.path.realpath(getattr(sys, "_base_executable", sys.executable))
        configure = ["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"]
        if not os.path.exists("/usr/bin/python3") or not os.path.samefile(python, "/usr/bin/python3"):
            configure.append(f"-DPython3_EXECUTABLE={python}")
        try:
            subprocess.run(configure, check=True, stdout=subprocess.DEVNULL)
            subprocess.run(["cmake", "--build", str(build), "--target", "wingman_python", "-j", str(os.cpu_count() or 1)],
                           check=True)
        except (OSError, subprocess.CalledProcessError) as e:
            sys.exit(f"wingman: building the extension with CMake in {build} failed ({e}); "
                     "expected the packages of scripts/setup.sh")
        built = sorted((build / "python" / "wingman").glob("_wingman*.so"))
        if not built:
            sys.exit(f"wingman: CMake built no _wingman extension in {build / 'python' / 'wingman'}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)
        # the shipped models travel with the package (wingman/models, found through $WINGMAN_MODELS)
        models = target.parent / "models"
        models.mkdir(exist_ok=True)
        for f in sorted((SOURCE / "models").glob("*.pt")) + [SOURCE / "models" / "SHA256SUMS"]:
            shutil.copyfile(f, models / f.name)


# setuptools' own files go under build/ (git-ignored), not beside the sources
(SOURCE / "build" / "setuptools").mkdir(parents=True, exist_ok=True)
setup(ext_modules=[Extension("wingman._wingman", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build/setuptools"}})
