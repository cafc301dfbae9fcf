// Refuses runs that would not fit in memory, before meshing and before factorising, instead of
// letting the OOM killer end them (issue: memory guard). The limit is the memory available to this
// process (MemAvailable, and the cgroup limit when there is one) or --max-memory.
#pragma once
#include <cstdint>
#include <string>

namespace sloshfem {

// Bytes available to this process now: the smallest of MemAvailable, the cgroup v1 / v2 limits less
// their usage, RLIMIT_AS less the mapped size and Slurm's job memory (io/machine_resources.hpp).
std::uint64_t available_memory_bytes();

// "4G", "512M", "300k" or plain bytes (k/M/G/T binary multiples); InputError naming `option`.
std::uint64_t parse_memory_size(const std::string& option, const std::string& text);

// Peak resident memory of a run with this mesh, by the measured model in io/pipeline/memory_guard.cpp:
// meshing (CGAL's triangulation and complex, per tetrahedron) and the modal / coupling solve
// (CHOLMOD factor ~ dofs^(5/4) on graded meshes, the modes' potentials, the tetrahedra and sparse
// matrices).
double predicted_peak_bytes(double tetrahedra, double dofs, double surface_dofs, int modes);

// "1.5 GB", "820 MB": for messages.
std::string format_bytes(double bytes);

}  // namespace sloshfem
