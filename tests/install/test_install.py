"""Installing and packaging aic: `cmake --install` into a temporary prefix and a consumer
project built against its CMake package; the Debian package of `cpack -G DEB`, its contents and
Depends, unpacked into a throwaway root and run; and, as root, installed on this machine with
apt-get (which resolves its Depends from Debian's archive), run and removed; and the same
resolution computed from an empty machine, so that a bare Debian 12 is shown to reach every
dependency.

Environment (set by CMakeLists.txt): AIC_SOURCE_DIR, AIC_BUILD_DIR (the build tree),
AIC_TEST_SCRATCH, AIC_VERSION, AIC_CMAKE, AIC_CPACK, AIC_CONSUMER_FLAGS.
Run as `python3 test_install.py CLASS`: exit code 77 when every test of it was skipped.
"""

import csv
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE_DIR = os.environ["AIC_SOURCE_DIR"]
BUILD_DIR = os.environ["AIC_BUILD_DIR"]
VERSION = os.environ["AIC_VERSION"]
CMAKE = os.environ.get("AIC_CMAKE", "cmake")
CPACK = os.environ.get("AIC_CPACK", "cpack")
PROGRAMS = ("aic-sim", "aic-compare", "aic-sweep", "aic-plot")
PYTHON_DEPENDS = ("python3", "python3-h5py", "python3-numpy", "python3-matplotlib",
                  "python3-yaml")
# Shared libraries the binaries link, as dpkg-shlibdeps names their Debian 12 packages. HDF5,
# yaml-cpp and Boost.Program_options are linked statically (AIC_STATIC_DEPENDENCIES, the
# default), so the package does not depend on them; so is the C++ runtime, except in the
# sanitizer builds (AIC_STATIC_RUNTIME).
# The Python module aic (AIC_PYTHON_MODULE=1 when built) links the shared C++ runtime, as the
# Python process's other C++ extensions do, and Debian's shared HDF5 and yaml-cpp (their archives
# are not position-independent code; docs/python.md).
CXX_RUNTIME = ("libstdc++6", "libgcc-s1")
MODULE_LIBRARIES = ("libhdf5-103-1", "libhdf5-cpp-103-1", "libhdf5-hl-100", "libyaml-cpp0.7")
PYTHON_MODULE = os.environ.get("AIC_PYTHON_MODULE", "0") == "1"
STATIC_RUNTIME = os.environ.get("AIC_STATIC_RUNTIME", "1") == "1"
SHARED_RUNTIME = not STATIC_RUNTIME or PYTHON_MODULE
# MuJoCo (the MuJoCo plant, lib/mujoco) is a shared library only.
MUJOCO = ("libmujoco2.2.2",)
LIBRARY_DEPENDS = (("libc6",) + MUJOCO + (CXX_RUNTIME if SHARED_RUNTIME else ())
                   + (MODULE_LIBRARIES if PYTHON_MODULE else ()))
STATICALLY_LINKED = (("libboost-program-options1.74.0",)
                     + (() if PYTHON_MODULE else MODULE_LIBRARIES[:2] + MODULE_LIBRARIES[3:])
                     + (() if SHARED_RUNTIME else CXX_RUNTIME))
PYTHON_PACKAGE = "lib/python3/dist-packages/aic"


def scratch(name):
    base = os.environ.get("AIC_TEST_SCRATCH") or tempfile.gettempdir()
    os.makedirs(base, exist_ok=True)
    for old in glob.glob(os.path.join(glob.escape(base), f"{name}-*")):
        shutil.rmtree(old, ignore_errors=True)
    return tempfile.mkdtemp(prefix=name + "-", dir=base)


def run(command, env=None, timeout=300, check=True, **kwargs):
    full_env = dict(os.environ)
    full_env.update(env or {})
    done = subprocess.run(command, env=full_env, capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL, **kwargs)
    if check and done.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited with {done.returncode}:\n"
                             f"{done.stdout}\n{done.stderr}")
    return done


def clean_env(folder):
    """No AIC_SIM, and a PATH without any aic program whose python3 fails: the installed
    scripts must find their aic-sim and use the system Python by themselves."""
    bin_dir = os.path.join(folder, "decoy-bin")
    os.makedirs(bin_dir, exist_ok=True)
    decoy = os.path.join(bin_dir, "python3")
    with open(decoy, "w") as stream:
        stream.write("#!/bin/sh\necho 'decoy python3 on PATH was used' >&2\nexit 97\n")
    os.chmod(decoy, 0o755)
    env = {k: v for k, v in os.environ.items() if k != "AIC_SIM"}
    env["PATH"] = bin_dir + os.pathsep + "/usr/sbin:/usr/bin:/sbin:/bin"
    return env


def run_clean(command, env, **kwargs):
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL, **kwargs)
    if done.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited with {done.returncode}:\n"
                             f"{done.stdout}\n{done.stderr}")
    return done


def check_programs_work(test, prefix, folder):
    """Runs the four programs of an installed tree at `prefix` (PREFIX/bin, PREFIX/share/aic)
    with a clean environment."""
    env = clean_env(folder)
    bin_dir = os.path.join(prefix, "bin")
    configs = os.path.join(prefix, "share", "aic", "configs")
    trace = os.path.join(folder, "ring.h5")
    run_clean([os.path.join(bin_dir, "aic-sim"),
               os.path.join(configs, "paper", "test2_ring_contact.yaml"), "-o", trace, "-q",
               "--set", "simulation.duration=0.1"], env)
    same = run_clean([os.path.join(bin_dir, "aic-compare"), trace, trace], env)
    test.assertIn("PASS", same.stdout)
    # A two-point sweep of an installed config, with no AIC_SIM: the installed aic-sim runs it.
    sweep = os.path.join(folder, "sweep.yaml")
    with open(sweep, "w") as stream:
        stream.write(f"base: {os.path.join(configs, 'paper', 'test1_unconstrained.yaml')}\n"
                     "set:\n  simulation.duration: 0.05\n"
                     "parameters:\n  controller.proportional_gain:\n"
                     "    values: [10000.0, 15000.0]\n    broadcast: true\n")
    out = os.path.join(folder, "sweep")
    run_clean([os.path.join(bin_dir, "aic-sweep"), "run", sweep, "-o", out, "-j", "2"], env)
    with open(os.path.join(out, "plan.json")) as stream:
        plan = json.load(stream)
    test.assertEqual(os.path.realpath(plan["aic_sim"]),
                     os.path.realpath(os.path.join(bin_dir, "aic-sim")))
    with open(os.path.join(out, "results.csv"), newline="") as stream:
        rows = list(csv.DictReader(stream))
    test.assertEqual([r["status"] for r in rows], ["completed", "completed"])
    figures = os.path.join(folder, "figures")
    drawn = run_clean([os.path.join(bin_dir, "aic-plot"), "trace", trace, "-o", figures,
                       "--only", "path,contact_force"], env)
    test.assertEqual(sorted(os.path.basename(p) for p in drawn.stdout.split()),
                     ["contact_force.png", "path.png"])


class InstallTree(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = scratch("install-tree")
        cls.prefix = os.path.join(cls.folder, "prefix")
        run([CMAKE, "--install", BUILD_DIR, "--prefix", cls.prefix])

    def test_tree_holds_programs_headers_libraries_configs_docs_and_cmake_package(self):
        for relative in (
                *(os.path.join("bin", p) for p in PROGRAMS),
                "include/aic/runner/runner.hpp", "include/aic/io/trace.hpp",
                "include/aic/model/planar2r.hpp", "include/aic/compare/compare.hpp",
                "lib/libaic_io.a", "lib/libaic_runner.a", "lib/libaic_compare.a",
                "lib/cmake/aic/aicConfig.cmake", "lib/cmake/aic/aicConfigVersion.cmake",
                "lib/cmake/aic/aicTargets.cmake",
                "share/aic/configs/paper/test1_unconstrained.yaml",
                "share/aic/configs/sweeps/test1_kp_kd.yaml",
                "share/aic/python/aic_tools/engine.py", "share/aic/python/aic_tools/plot_cli.py",
                "share/doc/aic/README.md", "share/doc/aic/docs/hdf5-format.md"):
            self.assertTrue(os.path.isfile(os.path.join(self.prefix, relative)), relative)
        for program in PROGRAMS:
            self.assertTrue(os.access(os.path.join(self.prefix, "bin", program), os.X_OK))
        # Private headers of io stay private.
        self.assertFalse(os.path.exists(os.path.join(self.prefix, "include", "aic", "io",
                                                     "hdf5_util.hpp")))

    def test_consumer_project_finds_the_package_builds_and_runs(self):
        build = os.path.join(self.folder, "consumer-build")
        flags = os.environ.get("AIC_CONSUMER_FLAGS", "")
        configured = run([CMAKE, "-S", os.path.join(SOURCE_DIR, "tests", "install", "consumer"),
                          "-B", build, f"-DCMAKE_PREFIX_PATH={self.prefix}",
                          "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_CXX_FLAGS={flags}",
                          f"-DCMAKE_EXE_LINKER_FLAGS={flags}"])
        # The package's data folder is this prefix's, not /usr's (its dependencies' package
        # files, read after it, set PACKAGE_PREFIX_DIR to theirs).
        self.assertIn(f"-- aic_SHARE_DIR: {os.path.join(self.prefix, 'share', 'aic')}\n",
                      configured.stdout)
        run([CMAKE, "--build", build])
        trace = os.path.join(self.folder, "consumer.h5")
        done = run([os.path.join(build, "consumer"),
                    os.path.join(self.prefix, "share", "aic", "configs", "paper",
                                 "test1_unconstrained.yaml"), trace])
        self.assertIn("status: completed", done.stdout)
        self.assertIn("simulated: 0.05 s in 500 RK4 steps", done.stdout)
        self.assertIn("x(q = 0) = [0.000, -0.900] m", done.stdout)
        self.assertTrue(os.path.isfile(trace))

    def test_exported_targets_hold_no_path_of_this_machine_nor_a_definition_for_the_user(self):
        # Relocatable: the static libraries' dependencies are imported targets that the
        # consumer's find_dependency defines (no /usr/lib/... archive), and EIGEN_DONT_VECTORIZE
        # is only on the opt-in target aic::eigen_as_built.
        folder = os.path.join(self.prefix, "lib", "cmake", "aic")
        for name in os.listdir(folder):
            if not name.startswith("aicTargets"):
                continue
            with open(os.path.join(folder, name)) as f:
                text = f.read()
            self.assertNotIn("/usr/lib", text, name)
            self.assertNotIn(".a;", text, name)
            self.assertNotIn(BUILD_DIR, text, name)
            if name == "aicTargets.cmake":
                # One definition, on aic::eigen_as_built's block only.
                self.assertEqual(text.count("EIGEN_DONT_VECTORIZE"), 1)
                block = text[text.index("set_target_properties(aic::eigen_as_built"):]
                self.assertIn("EIGEN_DONT_VECTORIZE", block[:block.index(")")])

    def test_installed_examples_build_against_the_package_and_run(self):
        build = os.path.join(self.folder, "examples-build")
        flags = os.environ.get("AIC_CONSUMER_FLAGS", "")
        run([CMAKE, "-S", os.path.join(self.prefix, "share", "aic", "examples", "cpp"),
             "-B", build, f"-DCMAKE_PREFIX_PATH={self.prefix}", "-DCMAKE_BUILD_TYPE=Release",
             f"-DCMAKE_CXX_FLAGS={flags}", f"-DCMAKE_EXE_LINKER_FLAGS={flags}"])
        run([CMAKE, "--build", build])
        done = run([os.path.join(build, "scenario_in_memory")])
        self.assertIn("status: completed\n", done.stdout)
        self.assertIn("rows: 501,", done.stdout)
        self.assertIn("refused: controller.impedance.inertia[0]: must be > 0, got 0", done.stdout)
        done = run([os.path.join(build, "own_loop")])
        self.assertIn("samples: 500,", done.stdout)
        self.assertIn("bit for bit: yes (0 of 500 differ)", done.stdout)
        self.assertIn("problem: controller.impedance.inertia[0]: must be > 0, got 0", done.stdout)
        self.assertIn("problem: controller.kinematic_filter_cutoff: must be a finite number, "
                      "got nan", done.stdout)
        self.assertIn("refused: 2 problems", done.stdout)

    def test_code_of_another_eigen_alignment_is_refused_unless_it_links_eigen_as_built(self):
        # -mavx gives Eigen's objects an alignment of 32 bytes, the libraries' is 16: the
        # structs of a Scenario would have other offsets. The headers refuse it at compile time;
        # aic::eigen_as_built makes it the libraries' layout.
        project = os.path.join(self.folder, "alignment")
        os.makedirs(project, exist_ok=True)
        with open(os.path.join(project, "CMakeLists.txt"), "w") as f:
            f.write("cmake_minimum_required(VERSION 3.25)\nproject(alignment LANGUAGES CXX)\n"
                    "find_package(aic CONFIG REQUIRED)\n"
                    "add_library(refused OBJECT main.cpp)\n"
                    "target_link_libraries(refused PRIVATE aic::runner)\n"
                    "add_library(accepted OBJECT main.cpp)\n"
                    "target_link_libraries(accepted PRIVATE aic::runner aic::eigen_as_built)\n")
        with open(os.path.join(project, "main.cpp"), "w") as f:
            f.write('#include "aic/runner/runner.hpp"\n'
                    "int size() { return static_cast<int>(sizeof(aic::io::Scenario)); }\n")
        build = os.path.join(project, "build")
        run([CMAKE, "-S", project, "-B", build, f"-DCMAKE_PREFIX_PATH={self.prefix}",
             "-DCMAKE_CXX_FLAGS=-mavx"])
        run([CMAKE, "--build", build, "--target", "accepted"])
        refused = run([CMAKE, "--build", build, "--target", "refused"], check=False)
        self.assertNotEqual(refused.returncode, 0)
        self.assertIn("aic's libraries are compiled with Eigen's static alignment of 16 bytes",
                      refused.stdout + refused.stderr)

    def test_installed_programs_run_and_scripts_use_the_installed_aic_sim(self):
        check_programs_work(self, self.prefix, os.path.join(self.folder, "programs"))

    @unittest.skipUnless(PYTHON_MODULE, "the Python module aic is not built")
    def test_installed_python_module_runs_a_shipped_scenario(self):
        check_python_module_works(self, self.prefix, os.path.join(self.folder, "python"))


def check_python_module_works(test, prefix, folder):
    """The installed package aic, imported from PREFIX's dist-packages by /usr/bin/python3 (not
    from the build tree), runs an installed scenario and writes its trace."""
    os.makedirs(folder, exist_ok=True)
    package = os.path.join(prefix, PYTHON_PACKAGE)
    test.assertTrue(os.path.isfile(os.path.join(package, "__init__.py")), package)
    test.assertEqual(len(glob.glob(os.path.join(package, "_aic.cpython-*.so"))), 1)
    trace = os.path.join(folder, "python.h5")
    code = ("import aic, sys\n"
            "r = aic.run(aic.load(sys.argv[1], {'simulation.duration': 0.05}))\n"
            "print(aic.__file__, r.status, r.traces['/time'].shape, r.write(sys.argv[2]))\n")
    done = run(["/usr/bin/python3", "-c", code,
                os.path.join(prefix, "share", "aic", "configs", "paper",
                             "test1_unconstrained.yaml"), trace],
               env={"PYTHONPATH": os.path.dirname(package)}, cwd=folder)
    test.assertEqual(done.stdout.split(),
                     [os.path.join(package, "__init__.py"), "completed", "(51,)", trace])


def make_package(folder):
    out = os.path.join(folder, "package")
    run([CPACK, "-G", "DEB", "--config", os.path.join(BUILD_DIR, "CPackConfig.cmake"), "-B",
         out], cwd=BUILD_DIR)
    package = os.path.join(out, f"aic_{VERSION}_amd64.deb")
    if not os.path.isfile(package):
        raise AssertionError(f"cpack wrote no {os.path.basename(package)}: "
                             f"{os.listdir(out)}")
    return package


def depends(package):
    field = run(["dpkg-deb", "-f", package, "Depends"]).stdout.strip()
    return [entry.strip().split(" ")[0] for entry in field.split(",") if entry.strip()]


class DebianPackage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = scratch("package")
        cls.package = make_package(cls.folder)

    def test_control_fields_and_depends_from_the_binaries_and_the_scripts(self):
        self.assertEqual(run(["dpkg-deb", "-f", self.package, "Package"]).stdout.strip(), "aic")
        self.assertEqual(run(["dpkg-deb", "-f", self.package, "Version"]).stdout.strip(),
                         VERSION)
        self.assertEqual(run(["dpkg-deb", "-f", self.package,
                              "Architecture"]).stdout.strip(), "amd64")
        names = depends(self.package)
        for name in PYTHON_DEPENDS + LIBRARY_DEPENDS:
            self.assertIn(name, names)
        for name in STATICALLY_LINKED:
            self.assertNotIn(name, names)
        # No entry twice (python3 may stand with a version range: "python3 (>= 3.11), python3
        # (<< 3.12)" for the module).
        field = run(["dpkg-deb", "-f", self.package, "Depends"]).stdout.strip()
        entries = [e.strip() for e in field.split(",") if e.strip()]
        self.assertEqual(len(entries), len(set(entries)), entries)

    def test_contents_under_usr(self):
        listing = run(["dpkg-deb", "-c", self.package]).stdout
        paths = {line.split()[-1].lstrip(".") for line in listing.splitlines() if line.strip()}
        for path in (*(f"/usr/bin/{p}" for p in PROGRAMS),
                     "/usr/share/aic/configs/paper/test1_unconstrained.yaml",
                     "/usr/share/aic/configs/paper/test2_ring_contact.yaml",
                     "/usr/share/aic/python/aic_tools/sweep_cli.py",
                     "/usr/lib/cmake/aic/aicConfig.cmake", "/usr/include/aic/runner/runner.hpp",
                     "/usr/share/doc/aic/README.md",
                     *((f"/usr/{PYTHON_PACKAGE}/__init__.py",) if PYTHON_MODULE else ())):
            self.assertIn(path, paths)
        self.assertFalse([p for p in paths if "__pycache__" in p or p.endswith(".pyc")])

    def test_unpacked_into_a_throwaway_root_the_programs_run(self):
        root = os.path.join(self.folder, "root")
        run(["dpkg-deb", "-x", self.package, root])
        check_programs_work(self, os.path.join(root, "usr"), os.path.join(self.folder, "run"))
        if PYTHON_MODULE:
            check_python_module_works(self, os.path.join(root, "usr"),
                                      os.path.join(self.folder, "python"))


def package_lists_present():
    return bool(glob.glob("/var/lib/apt/lists/*_Packages*"))


def apt_get(*arguments):
    # Another dpkg or apt on the machine holds the lock for a while: apt waits for it.
    return run(["apt-get", "-o", "DPkg::Lock::Timeout=300", *arguments],
               env={"DEBIAN_FRONTEND": "noninteractive"}, timeout=900, check=False)


class DebianPackageOnThisMachine(unittest.TestCase):
    """`apt-get install ./aic_VERSION_amd64.deb` as a user runs it, the programs run from
    /usr/bin, `apt-get purge aic`. Only as root, and only if no package named aic is installed
    already (it is not this test's to replace). apt installs any Depends the machine lacks."""

    @classmethod
    def setUpClass(cls):
        if os.geteuid() != 0:
            raise unittest.SkipTest("not root: installing a package on this machine needs root")
        status = run(["dpkg-query", "-W", "-f=${Status}", "aic"], check=False).stdout
        if "installed" in status and "not-installed" not in status:
            raise unittest.SkipTest("a package named aic is already installed here; left alone")
        if not package_lists_present():
            raise unittest.SkipTest("no apt package lists on this machine (apt-get update has "
                                    "not run): apt could not resolve the package's Depends")
        cls.folder = scratch("machine")
        cls.package = make_package(cls.folder)

    def test_apt_resolves_depends_from_an_empty_machine(self):
        # The dependency resolution of a machine on which nothing at all is installed (an empty
        # dpkg status), computed by apt against this machine's package lists and not carried
        # out: every Depends of the package, and theirs, must be found in Debian 12's archive.
        empty = os.path.join(self.folder, "empty-status")
        open(empty, "w").close()
        planned = apt_get("install", "--simulate", "-o", f"Dir::State::status={empty}",
                          self.package)
        self.assertEqual(planned.returncode, 0, planned.stdout + planned.stderr)
        installed = {line.split()[1] for line in planned.stdout.splitlines()
                     if line.startswith("Inst ")}
        for name in ("aic",) + PYTHON_DEPENDS + LIBRARY_DEPENDS:
            self.assertIn(name, installed)
        self.assertNotIn("Broken", planned.stdout)

    def test_install_run_and_remove(self):
        installed = apt_get("install", "-y", "--no-install-recommends", self.package)
        try:
            self.assertEqual(installed.returncode, 0, installed.stdout + installed.stderr)
            for program in PROGRAMS:
                self.assertTrue(os.access(f"/usr/bin/{program}", os.X_OK), program)
            version = run(["/usr/bin/aic-sim", "--version"]).stdout
            self.assertTrue(version.startswith(f"aic-sim {VERSION}"), version)
            check_programs_work(self, "/usr", os.path.join(self.folder, "run"))
        finally:
            removed = apt_get("purge", "-y", "aic")
        self.assertEqual(removed.returncode, 0, removed.stdout + removed.stderr)
        for program in PROGRAMS:
            self.assertFalse(os.path.exists(f"/usr/bin/{program}"), program)
        self.assertFalse(os.path.exists("/usr/share/aic"))


if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromNames(sys.argv[1:] or ["__main__"],
                                                         sys.modules[__name__])
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if not result.wasSuccessful():
        sys.exit(1)
    if result.skipped and len(result.skipped) >= result.testsRun:
        for _, reason in result.skipped:
            print(f"skipped: {reason}")
        sys.exit(77)
