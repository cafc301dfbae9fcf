// Number formatting shared by the coupling/ CSV writers: shortest text that reads back to the
// same double, so that CSV files carry the full precision without 17-digit noise.
#pragma once
#include <charconv>
#include <string>

namespace sloshfem::csv {

inline void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace sloshfem::csv
