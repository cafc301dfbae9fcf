// report.html in headless Chromium (installed by tools/bootstrap.sh; its absence fails the test):
// the report of a real `analyze` run loads without console messages, its DOM has every section,
// the tables and the SVG plots, and its screenshot decodes to a light page with text and coloured
// plots.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/report_test_support.hpp"
#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sloshfem::report_test;

const std::string kChromium = "/usr/bin/chromium";


// Pixels of a screenshot: 8-bit RGB or RGBA, non-interlaced (what Chromium writes).
struct Image {
  int width = 0, height = 0;
  std::vector<std::array<unsigned char, 3>> rgb;
};

std::uint32_t big_endian(const std::string& s, std::size_t at) {
  return std::uint32_t((unsigned char)s[at]) << 24 | std::uint32_t((unsigned char)s[at + 1]) << 16 |
         std::uint32_t((unsigned char)s[at + 2]) << 8 | std::uint32_t((unsigned char)s[at + 3]);
}

// Decodes `png` (zlib inflate and the five PNG row filters); an empty image when unsupported.
Image decode_png(const std::string& png) {
  Image image;
  if (png.size() < 8 || png.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return image;
  int channels = 0;
  std::string compressed;
  for (std::size_t at = 8; at + 8 <= png.size();) {
    const std::uint32_t length = big_endian(png, at);
    const std::string type = png.substr(at + 4, 4);
    if (at + 12 + length > png.size()) return Image{};
    if (type == "IHDR") {
      image.width = int(big_endian(png, at + 8));
      image.height = int(big_endian(png, at + 12));
      const int depth = (unsigned char)png[at + 16], colour = (unsigned char)png[at + 17], interlace = (unsigned char)png[at + 20];
      if (depth != 8 || interlace != 0 || (colour != 2 && colour != 6)) return Image{};
      channels = colour == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      compressed += png.substr(at + 8, length);
    }
    at += 12 + length;
  }
  const std::size_t stride = std::size_t(image.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * std::size_t(image.height));
  uLongf size = raw.size();
  if (channels == 0 || uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(compressed.data()), compressed.size()) != Z_OK ||
      size != raw.size())
    return Image{};
  std::vector<unsigned char> previous(stride, 0), row(stride);
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* line = raw.data() + std::size_t(y) * (stride + 1);
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= std::size_t(channels) ? row[x - channels] : 0, b = previous[x],
                c = x >= std::size_t(channels) ? previous[x - channels] : 0;
      int predictor = 0;
      switch (line[0]) {
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: break;
      }
      row[x] = (unsigned char)(line[1 + x] + predictor);
    }
    for (int x = 0; x < image.width; ++x)
      image.rgb.push_back({row[std::size_t(x) * channels], row[std::size_t(x) * channels + 1], row[std::size_t(x) * channels + 2]});
    previous = row;
  }
  return image;
}

// Headless Chromium flags that work as root in a container without a display or D-Bus.
const std::string kChromiumFlags =
    " --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update"
    " --disable-sync --no-first-run --disable-dev-shm-usage --enable-logging=stderr --v=0";

// The report of a real `analyze` run (coarse default cylinder) in headless Chromium: the DOM it
// builds has every section, the tables and the SVG plots, the page logs no console message
// (Chromium's "CONSOLE" log lines: script errors, failed loads), and the 1200 x 3000 screenshot is
// a page with content: mostly white, but with dark text and coloured plots over a large area.
TEST(ReportHtml, HeadlessChromiumRendersAnAnalyzeReport) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: tools/bootstrap.sh installs it";
  TempDir tmp;
  const std::string out = tmp.file("analyze");
  ASSERT_EQ(run(quote(binary()) + " analyze " + quote(kSourceDir + "/data/tanks/cylinder.yaml") + " --size 0.2 --quiet --out " +
                    quote(out),
                tmp.file("analyze.log")),
            0)
      << read_file(tmp.file("analyze.log"));
  const std::string report = out + "/report.html", url = quote("file://" + report);
  const std::string profile = " --user-data-dir=" + quote(tmp.file("profile"));

  const std::string dom = tmp.file("dom.html"), dom_log = tmp.file("dom.log");
  const int dom_status = std::system(("timeout 180 " + kChromium + kChromiumFlags + profile + " --dump-dom " + url + " >" +
                                      quote(dom) + " 2>" + quote(dom_log))
                                         .c_str());
  ASSERT_EQ(dom_status, 0) << read_file(dom_log);
  const std::string page = read_file(dom);
  for (std::string title : kSectionTitles) {
    // The serialised DOM has characters where the source has entities.
    if (const auto at = title.find("&omega;"); at != std::string::npos) title.replace(at, 7, "\u03c9");
    EXPECT_NE(page.find(title), std::string::npos) << title << " not in the DOM";
  }
  EXPECT_GE(count(page, "<table"), 6u) << "inputs, liquid, mesh, modes, inertia, reduced model tables";
  EXPECT_GE(count(page, "<svg"), 3u) << "free-surface, D(omega) and profile plots";
  EXPECT_GE(count(page, "<polygon") + count(page, "<path") + count(page, "<polyline"), 50u);
  EXPECT_NE(page.find("</html>"), std::string::npos) << "the page did not finish loading";
  const std::string log = read_file(dom_log);
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << "console messages while loading the report:\n" << log;

  const std::string shot = tmp.file("shot.png"), shot_log = tmp.file("shot.log");
  run("timeout 180 " + kChromium + kChromiumFlags + profile + " --screenshot=" + quote(shot) + " --window-size=1200,3000 " + url,
      shot_log);
  ASSERT_TRUE(fs::exists(shot)) << read_file(shot_log);
  const std::string png = read_file(shot);
  EXPECT_GT(png.size(), 50000u) << "a blank 1200 x 3000 page compresses to a few kB";
  const Image image = decode_png(png);
  ASSERT_EQ(image.width, 1200);
  ASSERT_EQ(image.height, 3000);
  std::size_t dark = 0, coloured = 0, non_white = 0;
  double sum = 0, sum2 = 0;
  for (const auto& [r, g, b] : image.rgb) {
    const int lo = std::min({r, g, b}), hi = std::max({r, g, b});
    const double luminance = 0.299 * r + 0.587 * g + 0.114 * b;
    sum += luminance;
    sum2 += luminance * luminance;
    dark += luminance < 100;
    coloured += hi - lo > 60;
    non_white += lo < 240;
  }
  const double n = double(image.rgb.size()), mean = sum / n, stddev = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  std::printf("screenshot: %zu bytes, mean luminance %.1f, stddev %.1f, dark %.2f%%, coloured %.2f%%, non-white %.2f%%\n",
              png.size(), mean, stddev, 100 * dark / n, 100 * coloured / n, 100 * non_white / n);
  EXPECT_GT(mean, 150) << "a light page";
  EXPECT_GT(stddev, 20) << "a uniform image";
  EXPECT_GT(dark / n, 0.005) << "too little text";
  EXPECT_GT(coloured / n, 0.01) << "no coloured plots";
  EXPECT_GT(non_white / n, 0.03);
  // Keep a copy for a person to look at.
  if (const char* keep = std::getenv("SLOSHFEM_REPORT_SHOT")) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);
  if (const char* keep = std::getenv("SLOSHFEM_REPORT_HTML")) fs::copy_file(report, keep, fs::copy_options::overwrite_existing);
}

}  // namespace
