// deckland_pad: the printout is to scale at the DPI asked for; bad arguments exit non-zero.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kTool = std::string(DECKLAND_TOOLS_DIR) + "/deckland_pad";
const std::string kPad = std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml";

int run(const std::string& args) {
  const int rc = std::system((kTool + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Gray {
  png_uint_32 width = 0, height = 0, ppm_x = 0;
  std::vector<std::vector<unsigned char>> rows;
};

Gray readPng(const std::string& path) {
  Gray g;
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) return g;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, fp);
  png_read_info(png, info);
  g.width = png_get_image_width(png, info);
  g.height = png_get_image_height(png, info);
  png_uint_32 ppm_y = 0;
  int unit = 0;
  png_get_pHYs(png, info, &g.ppm_x, &ppm_y, &unit);
  g.rows.assign(g.height, std::vector<unsigned char>(g.width));
  for (auto& r : g.rows) png_read_row(png, r.data(), nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);
  return g;
}

}  // namespace

TEST(PadTool, PngIsToScale) {
  const std::string out = "pad_tool_test.png";
  ASSERT_EQ(run("--pad " + kPad + " --out " + out + " --dpi 254"), 0);  // 254 dpi: 10 px per mm
  const Gray g = readPng(out);
  ASSERT_GT(g.width, 0u);
  EXPECT_EQ(g.ppm_x, 10000u);  // pHYs says 10000 px per metre, so it prints at 100 %
  // Page: 70 cm pad + 3 cm margins = 76 cm wide.
  EXPECT_NEAR(static_cast<double>(g.width), 7600.0, 2.0);
  // The row through the pad centre (3 cm margin + 35 cm) crosses the 10 cm centre tag's black
  // square: its black run there is 100 mm = 1000 px wide.
  const auto& row = g.rows[300 + 3500];
  int first = -1, last = -1;
  for (int u = 3300; u < 4300; ++u) {
    if (row[u] == 0) {
      if (first < 0) first = u;
      last = u;
    }
  }
  ASSERT_GE(first, 0);
  EXPECT_NEAR(last - first + 1, 1000, 2);
  EXPECT_NEAR(0.5 * (first + last), 3800, 2);  // centred on the pad
}

TEST(PadTool, SvgIsInMillimetres) {
  const std::string out = "pad_tool_test.svg";
  ASSERT_EQ(run("--pad " + kPad + " --out " + out), 0);
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_NE(s.str().find("width=\"760mm\""), std::string::npos);
  for (int id = 0; id < 5; ++id) {
    EXPECT_NE(s.str().find("id=\"tag" + std::to_string(id) + "\""), std::string::npos);
  }
  EXPECT_NE(s.str().find("10 cm"), std::string::npos);
}

TEST(PadTool, RefusesBadArguments) {
  EXPECT_NE(run("--pad " + kPad + " --out pad.jpg"), 0);
  EXPECT_NE(run("--pad /nonexistent.yaml --out pad.png"), 0);
  EXPECT_NE(run("--pad " + kPad + " --out pad.png --dpi 0"), 0);
  EXPECT_NE(run("--out pad.png"), 0);
  std::ofstream("bad_pad.yaml") << "tags:\n  - {id: 0, size: -1, position: [0, 0, 0]}\n";
  EXPECT_EQ(run("--pad bad_pad.yaml --out pad.png"), 1);
}
