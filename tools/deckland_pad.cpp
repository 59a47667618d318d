// deckland_pad: the printable landing pad, to scale, with tag ids and a scale bar.
//
//   deckland_pad --pad PAD.yaml --out pad.png|pad.svg [--dpi D]
//
// The page shows the pad seen from above: page right is the pad's +x (the bow), page up its +y.
// A tag with yaw 0 is printed upright, as apriltag_to_image() draws it (docs/architecture.md tag
// frame). PNG carries its DPI (pHYs chunk) so that printing at 100 % gives the layout's sizes; SVG
// gives its size in millimetres.
#include <CLI/CLI.hpp>
#include <png.h>
#include <visp3/core/vpFont.h>
#include <visp3/core/vpImage.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "deckland/input_error.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/tag_family.h"

namespace {

constexpr double kMetresPerInch = 0.0254;
constexpr double kMarginM = 0.03;  // white margin around the pad on the page
constexpr double kFooterM = 0.06;  // room under the pad for the scale bar and caption

struct Page {
  double pad_x_m, pad_y_m;   // pad extent printed (from the layout, or the tags' extent)
  double width_m, height_m;  // whole page
  // page coordinates (metres, origin top-left, y down) of pad point (x, y)
  double u(double x) const { return kMarginM + 0.5 * pad_x_m + x; }
  double v(double y) const { return kMarginM + 0.5 * pad_y_m - y; }
};

Page layoutPage(const deckland::PadLayout& pad) {
  Page p{};
  p.pad_x_m = pad.size_m.x();
  p.pad_y_m = pad.size_m.y();
  if (p.pad_x_m <= 0 || p.pad_y_m <= 0) {  // no extent given: the tags' printed extent, centred
    const double ratio = deckland::tagFamilyInfo(pad.family)->printedOverBlack();
    double reach = 0;
    for (const auto& t : pad.tags) {
      reach = std::max(reach, std::max(std::abs(t.position_m.x()), std::abs(t.position_m.y())) +
                                  0.5 * std::sqrt(2.0) * ratio * t.size_m);
    }
    p.pad_x_m = p.pad_y_m = 2 * reach;
  }
  p.width_m = p.pad_x_m + 2 * kMarginM;
  p.height_m = p.pad_y_m + 2 * kMarginM + kFooterM;
  return p;
}

std::string caption(const deckland::PadLayout& pad, const Page& page) {
  std::ostringstream s;
  s << pad.family << ", " << pad.tags.size() << " tags, pad " << page.pad_x_m * 100 << " x "
    << page.pad_y_m * 100 << " cm; bow ->";
  return s.str();
}

// --- PNG -----------------------------------------------------------------------------------------

void writePng(const std::string& path, const vpImage<unsigned char>& img, double dpi) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw std::runtime_error(path + ": cannot write the file");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw std::runtime_error(path + ": writing the PNG failed");
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, img.getWidth(), img.getHeight(), 8, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const auto ppm = static_cast<png_uint_32>(std::lround(dpi / kMetresPerInch));
  png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
  png_write_info(png, info);
  for (unsigned r = 0; r < img.getHeight(); ++r) png_write_row(png, img[r]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) throw std::runtime_error(path + ": writing the file failed");
}

void renderPng(const deckland::PadLayout& pad, const Page& page, double dpi,
               const std::string& out) {
  const double px_per_m = dpi / kMetresPerInch;
  const auto W = static_cast<unsigned>(std::ceil(page.width_m * px_per_m));
  const auto H = static_cast<unsigned>(std::ceil(page.height_m * px_per_m));
  if (static_cast<double>(W) * H > 4.0e8)
    throw std::runtime_error("--dpi too high: the page would exceed 400 Mpx");
  vpImage<unsigned char> img(H, W, 255);

  // Pad outline (thin grey), so that the pad's edge can be cut along.
  const int line_px = std::max(1, static_cast<int>(std::lround(0.001 * px_per_m)));
  const int u0 = static_cast<int>(page.u(-0.5 * page.pad_x_m) * px_per_m);
  const int u1 = static_cast<int>(page.u(0.5 * page.pad_x_m) * px_per_m);
  const int v0 = static_cast<int>(page.v(0.5 * page.pad_y_m) * px_per_m);
  const int v1 = static_cast<int>(page.v(-0.5 * page.pad_y_m) * px_per_m);
  for (int u = u0; u <= u1; ++u) {
    for (int k = 0; k < line_px; ++k) {
      img[v0 + k][u] = 160;
      img[v1 - k][u] = 160;
    }
  }
  for (int v = v0; v <= v1; ++v) {
    for (int k = 0; k < line_px; ++k) {
      img[v][u0 + k] = 160;
      img[v][u1 - k] = 160;
    }
  }

  // Tags: inverse mapping of every page pixel inside a tag's printed square to its cell.
  vpFont font(std::max(12, static_cast<int>(0.012 * px_per_m)), vpFont::GENERIC_MONOSPACE);
  for (const auto& t : pad.tags) {
    int cells = 0;
    const auto bmp = deckland::tagBitmap(pad.family, t.id, &cells);
    const double cell_m = t.size_m / deckland::tagFamilyInfo(pad.family)->width_at_border;
    const double half = 0.5 * cells * cell_m;
    const double c = std::cos(t.yaw_rad), s = std::sin(t.yaw_rad);
    const double reach = half * std::sqrt(2.0);
    const int ua = std::max(0, static_cast<int>((page.u(t.position_m.x() - reach)) * px_per_m));
    const int ub =
        std::min<int>(W - 1, static_cast<int>((page.u(t.position_m.x() + reach)) * px_per_m) + 1);
    const int va = std::max(0, static_cast<int>((page.v(t.position_m.y() + reach)) * px_per_m));
    const int vb =
        std::min<int>(H - 1, static_cast<int>((page.v(t.position_m.y() - reach)) * px_per_m) + 1);
    for (int v = va; v <= vb; ++v) {
      for (int u = ua; u <= ub; ++u) {
        // pixel centre -> pad frame -> tag frame (x right, y up)
        const double x = (u + 0.5) / px_per_m - kMarginM - 0.5 * page.pad_x_m - t.position_m.x();
        const double y = kMarginM + 0.5 * page.pad_y_m - (v + 0.5) / px_per_m - t.position_m.y();
        const double tx = c * x + s * y, ty = -s * x + c * y;
        if (std::abs(tx) >= half || std::abs(ty) >= half) continue;
        const int col = static_cast<int>((tx + half) / cell_m);
        const int row = static_cast<int>((half - ty) / cell_m);  // row 0 on top
        img[v][u] = bmp[static_cast<std::size_t>(row) * cells + col];
      }
    }
    // id under the tag's printed square (outside the quiet border, so it never disturbs detection)
    const std::string label = "id " + std::to_string(t.id);
    const double below = t.position_m.y() - half * (std::abs(c) + std::abs(s));
    font.drawText(
        img, label,
        vpImagePoint(page.v(below) * px_per_m + 2,
                     page.u(t.position_m.x()) * px_per_m - font.getMeasure(label).get_u() / 2),
        90);
  }

  // Scale bar: 10 cm, with ticks every centimetre.
  const double bar_y = kMarginM + page.pad_y_m + 0.02;
  const int bx0 = static_cast<int>(kMarginM * px_per_m);
  const int bx1 = static_cast<int>((kMarginM + 0.10) * px_per_m);
  const int by = static_cast<int>(bar_y * px_per_m);
  const int bh = std::max(2, static_cast<int>(0.003 * px_per_m));
  for (int v = by; v < by + bh && v < static_cast<int>(H); ++v)
    for (int u = bx0; u <= bx1 && u < static_cast<int>(W); ++u) img[v][u] = 0;
  for (int k = 0; k <= 10; ++k) {
    const int u = bx0 + static_cast<int>(k * 0.01 * px_per_m);
    for (int v = by - bh; v < by; ++v)
      if (u < static_cast<int>(W)) img[v][u] = 0;
  }
  font.drawText(img, "10 cm", vpImagePoint(by + bh + 2, bx0), 0);
  font.drawText(img, caption(pad, page),
                vpImagePoint(by - font.getHeight() / 2.0, bx1 + 0.03 * px_per_m), 0);
  writePng(out, img, dpi);
}

// --- SVG -----------------------------------------------------------------------------------------

void renderSvg(const deckland::PadLayout& pad, const Page& page, const std::string& out) {
  std::ofstream f(out);
  if (!f) throw std::runtime_error(out + ": cannot write the file");
  const double mm = 1000.0;  // user units are millimetres
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << page.width_m * mm << "mm\" height=\""
    << page.height_m * mm << "mm\" viewBox=\"0 0 " << page.width_m * mm << " " << page.height_m * mm
    << "\" shape-rendering=\"crispEdges\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<rect x=\"" << kMarginM * mm << "\" y=\"" << kMarginM * mm << "\" width=\""
    << page.pad_x_m * mm << "\" height=\"" << page.pad_y_m * mm
    << "\" fill=\"none\" stroke=\"#a0a0a0\" stroke-width=\"0.5\"/>\n";
  for (const auto& t : pad.tags) {
    int cells = 0;
    const auto bmp = deckland::tagBitmap(pad.family, t.id, &cells);
    const double cell = t.size_m / deckland::tagFamilyInfo(pad.family)->width_at_border * mm;
    const double half = 0.5 * cells * cell;
    // Tag frame (x right, y up) to page (y down): translate to the centre, rotate by -yaw.
    f << "<g id=\"tag" << t.id << "\" transform=\"translate(" << page.u(t.position_m.x()) * mm
      << "," << page.v(t.position_m.y()) * mm << ") rotate(" << -t.yaw_rad * 180.0 / M_PI
      << ")\">\n";
    f << "<rect x=\"" << -half << "\" y=\"" << -half << "\" width=\"" << 2 * half << "\" height=\""
      << 2 * half << "\" fill=\"white\"/>\n";
    for (int r = 0; r < cells; ++r) {
      for (int c = 0; c < cells; ++c) {
        if (bmp[static_cast<std::size_t>(r) * cells + c] != 0) continue;
        f << "<rect x=\"" << -half + c * cell << "\" y=\"" << -half + r * cell << "\" width=\""
          << cell << "\" height=\"" << cell << "\" fill=\"black\"/>\n";
      }
    }
    f << "</g>\n";
    const double below = half * (std::abs(std::cos(t.yaw_rad)) + std::abs(std::sin(t.yaw_rad)));
    f << "<text x=\"" << page.u(t.position_m.x()) * mm << "\" y=\""
      << page.v(t.position_m.y()) * mm + below + 4.5
      << "\" font-family=\"monospace\" font-size=\"5\" text-anchor=\"middle\" fill=\"#5a5a5a\">id "
      << t.id << "</text>\n";
  }
  const double by = (kMarginM + page.pad_y_m + 0.02) * mm;
  f << "<rect x=\"" << kMarginM * mm << "\" y=\"" << by
    << "\" width=\"100\" height=\"3\" fill=\"black\"/>\n";
  for (int k = 0; k <= 10; ++k) {
    f << "<rect x=\"" << kMarginM * mm + k * 10 << "\" y=\"" << by - 3
      << "\" width=\"0.4\" height=\"3\" fill=\"black\"/>\n";
  }
  f << "<text x=\"" << kMarginM * mm << "\" y=\"" << by + 9
    << "\" font-family=\"monospace\" font-size=\"5\">10 cm</text>\n"
    << "<text x=\"" << (kMarginM + 0.12) * mm << "\" y=\"" << by + 3
    << "\" font-family=\"monospace\" font-size=\"5\">"
    << caption(pad, page).replace(caption(pad, page).size() - 2, 2, "&gt;") << "</text>\n</svg>\n";
  if (!f) throw std::runtime_error(out + ": writing the file failed");
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deckland_pad: the printable landing pad, to scale, with tag ids and a scale bar"};
  std::string pad_path, out;
  double dpi = 300;
  app.add_option("--pad", pad_path, "pad layout YAML (docs/architecture.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "output file: .png (raster at --dpi) or .svg (vector, in mm)")
      ->required();
  app.add_option("--dpi", dpi, "dots per inch of the PNG (default 300)")
      ->check(CLI::Range(10.0, 2400.0));
  CLI11_PARSE(app, argc, argv);

  const bool png = endsWith(out, ".png"), svg = endsWith(out, ".svg");
  if (!png && !svg) {
    std::cerr << "deckland_pad: --out " << out << ": expected a .png or .svg file name\n";
    return 2;
  }
  try {
    const deckland::PadLayout pad = deckland::loadPadLayout(pad_path);
    const Page page = layoutPage(pad);
    if (png)
      renderPng(pad, page, dpi, out);
    else
      renderSvg(pad, page, out);
    std::cout << "deckland_pad: wrote " << out << " (" << page.width_m * 100 << " x "
              << page.height_m * 100 << " cm"
              << (png ? ", " + std::to_string(static_cast<int>(dpi)) + " dpi" : std::string())
              << ")\n";
  } catch (const deckland::InputError& e) {
    std::cerr << "deckland_pad: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "deckland_pad: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
