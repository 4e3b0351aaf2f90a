"""The restart round trip across processes, through the command line: script A runs 2N steps
writing a restart at N; script B (a new process) reads it, declares the same fixes and runs N.
Their final text dumps (floats written exactly) must be identical byte for byte."""
import subprocess
import sys

SETUP = """
units si
atom_style granular
boundary p p f
region box block 0 0.012 0 0.012 0 0.03 units box
create_box 1 box
lattice sc 0.002 origin 0.5 0.5 0.5
region lat block 0 0.012 0 0.012 0 0.008 units box
create_atoms 1 region lat
set type 1 diameter 0.002 density 2500
displace_atoms all random 0.00003 0.00003 0.00003 4242 units box
"""
MATERIALS = """
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 0.05
"""
MODEL = """
pair_style gran model jkr/general tangential history
pair_coeff * *
neighbor 0.0002 bin
timestep 1e-5
fix floor all wall/gran model jkr/general tangential history primitive type 1 zplane 0.0
fix integrate all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
"""
COLUMNS = "id type x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz"


def _run(tmp_path, name, text):
    (tmp_path / name).write_text(text)
    out = subprocess.run([sys.executable, "-m", "jkrdem", "run", name, "--quiet", "--threads", "1",
                          "--log", "none"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr


def test_restart_in_a_new_process_continues_bit_for_bit(tmp_path):
    _run(tmp_path, "in.a", SETUP + MATERIALS + MODEL + "run 150\nwrite_restart bed.h5\nrun 150\n"
         f"write_dump all custom a.dump {COLUMNS}\n")
    _run(tmp_path, "in.b", "read_restart bed.h5\n" + MODEL +
         f"run 150\nwrite_dump all custom b.dump {COLUMNS}\n")
    a = (tmp_path / "a.dump").read_text()
    b = (tmp_path / "b.dump").read_text()
    assert a.count("\n") > 140 and a == b
