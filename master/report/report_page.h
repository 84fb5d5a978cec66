// The report's HTML page, composed from the report's numbers and its rendered figures. Pure:
// the caller reads the SVG files and the scripts and writes the page.
#pragma once

#include <map>
#include <set>
#include <string>

#include "ribo/v1/report.pb.h"

namespace ribo {

struct PageParts {
  std::map<std::string, std::string> chart_svgs;  // Figure name -> SVG text, inlined.
  std::map<std::string, std::string> chart_titles;
  std::string folding_image;    // Relative path of the folding figure; empty for none.
  std::string trajectory_json;  // The replay (ribo.v1.Trajectory as JSON); empty for none.
  std::string viewer_script;    // The 3D viewer bundle, inlined; empty for none.
  // Gallery names with a video at videos/NAME.mp4 and a thumbnail at gallery/NAME.gif.
  std::set<std::string> videos;
};

// Gallery images are expected at gallery/<GalleryName(...)>.svg beside the page.
std::string GalleryName(const std::string& treatment, std::uint32_t run);
// The drawing of a MAP-Elites cell's robot: gallery/<GridCellName(...)>.svg.
std::string GridCellName(const std::string& treatment, std::uint32_t height_bin,
                         std::uint32_t fold_bin);

std::string RenderPage(const ::ribo::v1::Report& report, const PageParts& parts);

// Text made safe inside HTML elements and attributes.
std::string EscapeHtml(const std::string& text);

}  // namespace ribo
