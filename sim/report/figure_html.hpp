#pragma once
// A figure of the report as HTML: the inline SVG, a caption, and its downloads (the SVG as a
// data link that works without scripts; a PNG drawn from it by the page's one small script).
#include <string>

namespace servopneu::sim::report {

// `svg` is render_svg's output; `file_stem` names the downloads (<stem>.svg, <stem>.png).
std::string figure_html(const std::string& svg, const std::string& file_stem,
                        const std::string& caption_html = "");

// A data: URL holding `svg` as a standalone file (with its namespace), percent-encoded so
// that it needs no HTML escaping and reads as no fetched address.
std::string svg_data_url(const std::string& svg);

// The page's script: a click on a figure's PNG link draws its SVG into a canvas at twice
// the size and saves that. Nothing is fetched.
extern const char* const kDownloadScript;

}  // namespace servopneu::sim::report
