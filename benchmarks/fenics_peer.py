#!/usr/bin/python3
"""Peer computation for benchmarks/fenics_compare.py: the sloshing eigenvalues of an upright
cylinder (radius R, depth h) with FEniCSx (dolfinx, Debian's python3-dolfinx-real), the way a
careful user would write it: a gmsh volume mesh with curved tetrahedra (geometry of the element
order), either uniform of size LC or graded from the free surface (gmsh's Distance + Threshold
size field: LC on Gamma0, growing linearly to GRADE x LC at the bottom), Lagrange P2 or P3, the
Steklov pencil a(u, v) = lambda int_Gamma0 u v solved by SLEPc shift-invert with MUMPS. Runs
under mpirun (rank 0 prints). Prints one JSON line: dofs, the eigenvalues, and the wall time of
each stage.

Usage: [mpirun -n RANKS] /usr/bin/python3 benchmarks/fenics_peer.py LC [MODES] [ORDER] [GRADE]
       ORDER 2 (default) or 3; GRADE 1 (default): uniform, > 1: graded.
"""
import json
import sys
import time

start = time.monotonic()
import gmsh  # noqa: E402
import numpy as np  # noqa: E402
from mpi4py import MPI  # noqa: E402
from petsc4py import PETSc  # noqa: E402
from slepc4py import SLEPc  # noqa: E402
import ufl  # noqa: E402
import dolfinx.fem.petsc  # noqa: E402
from dolfinx import fem  # noqa: E402
from dolfinx.io import gmshio  # noqa: E402

RADIUS, DEPTH = 1.0, 1.0
SURFACE_TAG = 2


def main():
    lc = float(sys.argv[1])
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    order = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    grade = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    comm = MPI.COMM_WORLD
    timings = {"imports": time.monotonic() - start}

    t = time.monotonic()
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("cylinder")
    volume = gmsh.model.occ.addCylinder(0, 0, 0, 0, 0, DEPTH, RADIUS)
    gmsh.model.occ.synchronize()
    gmsh.model.addPhysicalGroup(3, [volume], 1)
    top = [s[1] for s in gmsh.model.getBoundary([(3, volume)], oriented=False)
           if abs(gmsh.model.occ.getCenterOfMass(2, s[1])[2] - DEPTH) < 1e-9]
    gmsh.model.addPhysicalGroup(2, top, SURFACE_TAG)
    if grade > 1.0:
        # Fine where the modes live (they decay like exp(-k z) below the surface).
        distance = gmsh.model.mesh.field.add("Distance")
        gmsh.model.mesh.field.setNumbers(distance, "SurfacesList", top)
        threshold = gmsh.model.mesh.field.add("Threshold")
        gmsh.model.mesh.field.setNumber(threshold, "InField", distance)
        gmsh.model.mesh.field.setNumber(threshold, "SizeMin", lc)
        gmsh.model.mesh.field.setNumber(threshold, "SizeMax", grade * lc)
        gmsh.model.mesh.field.setNumber(threshold, "DistMin", 0.0)
        gmsh.model.mesh.field.setNumber(threshold, "DistMax", DEPTH)
        gmsh.model.mesh.field.setAsBackgroundMesh(threshold)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    else:
        gmsh.option.setNumber("Mesh.CharacteristicLengthMin", lc)
        gmsh.option.setNumber("Mesh.CharacteristicLengthMax", lc)
    gmsh.option.setNumber("Mesh.ElementOrder", order)
    if comm.rank == 0:
        gmsh.model.mesh.generate(3)
    mesh, _, facet_tags = gmshio.model_to_mesh(gmsh.model, comm, 0, gdim=3)
    gmsh.finalize()
    timings["mesh"] = time.monotonic() - t

    t = time.monotonic()
    V = fem.FunctionSpace(mesh, ("Lagrange", order))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    ds = ufl.Measure("ds", domain=mesh, subdomain_data=facet_tags)
    # Shift sigma < 0 makes a - sigma b definite (a alone has the constants as kernel).
    sigma = -1.0
    K = dolfinx.fem.petsc.assemble_matrix(fem.form(ufl.inner(ufl.grad(u), ufl.grad(v)) * ufl.dx
                                                   - sigma * u * v * ds(SURFACE_TAG)))
    K.assemble()
    B = dolfinx.fem.petsc.assemble_matrix(fem.form(u * v * ds(SURFACE_TAG)))
    B.assemble()
    timings["assembly"] = time.monotonic() - t

    t = time.monotonic()
    eps = SLEPc.EPS().create(comm)
    eps.setOperators(K, B)
    eps.setProblemType(SLEPc.EPS.ProblemType.GHEP)
    st = eps.getST()
    st.setType(SLEPc.ST.Type.SINVERT)
    st.setShift(0.0)
    ksp = st.getKSP()
    ksp.setType("preonly")
    ksp.getPC().setType("cholesky")
    ksp.getPC().setFactorSolverType("mumps")
    eps.setWhichEigenpairs(SLEPc.EPS.Which.TARGET_MAGNITUDE)
    eps.setTarget(0.0)
    eps.setDimensions(count + 1)
    eps.setTolerances(1e-10, 1000)
    eps.solve()
    values = sorted(eps.getEigenvalue(i).real + sigma for i in range(eps.getConverged()))
    timings["eigen"] = time.monotonic() - t
    values = [x for x in values if x > 1e-8][:count]
    if comm.rank == 0:
        print(json.dumps({"dofs": V.dofmap.index_map.size_global, "lambda": values, "timings": timings}))


if __name__ == "__main__":
    main()
