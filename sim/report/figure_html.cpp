#include "sim/report/figure_html.hpp"

#include <cstdio>

#include "sim/report/svg_plot.hpp"

namespace servopneu::sim::report {

const char* const kDownloadScript = R"(
document.addEventListener('click', function (event) {
  var link = event.target.closest('a.png');
  if (!link) return;
  event.preventDefault();
  var image = new Image();
  image.onload = function () {
    var scale = 2, canvas = document.createElement('canvas');
    canvas.width = image.width * scale;
    canvas.height = image.height * scale;
    var context = canvas.getContext('2d');
    context.scale(scale, scale);
    context.drawImage(image, 0, 0);
    var save = document.createElement('a');
    save.download = link.getAttribute('data-file');
    save.href = canvas.toDataURL('image/png');
    document.body.appendChild(save);
    save.click();
    save.remove();
  };
  image.src = link.parentNode.querySelector('a.svg').href;
});
)";

std::string svg_data_url(const std::string& svg) {
  std::string standalone = svg;
  if (standalone.rfind("<svg", 0) == 0)
    standalone.insert(4, " xmlns=\"http://www.w3.org/2000/svg\"");
  std::string out = "data:image/svg+xml;charset=utf-8,";
  out.reserve(out.size() + standalone.size() * 11 / 10);
  for (const char c : standalone) {
    const auto byte = static_cast<unsigned char>(c);
    // Kept as is: what neither the URL (#, %) nor the attribute (", &, <, >) gives a
    // meaning to; ':' encoded so the namespace is not taken for an address.
    const bool plain = byte > 0x20 && byte < 0x7f && c != '%' && c != '#' && c != '"' && c != '&' &&
                       c != '<' && c != '>' && c != ':' && c != '\'';
    if (plain || c == ' ') {
      out += c;
    } else {
      char buffer[4];
      std::snprintf(buffer, sizeof buffer, "%%%02X", byte);
      out += buffer;
    }
  }
  return out;
}

std::string figure_html(const std::string& svg, const std::string& file_stem,
                        const std::string& caption_html) {
  const std::string name = xml_escape(file_stem);
  std::string out = "<figure class=\"fig\">\n" + svg + "<figcaption>";
  if (!caption_html.empty()) out += caption_html + " ";
  out += "<span class=\"downloads\"><a class=\"svg\" download=\"" + name + ".svg\" href=\"" +
         svg_data_url(svg) + "\">SVG</a> <a class=\"png\" href=\"#\" data-file=\"" + name +
         ".png\">PNG</a></span></figcaption>\n</figure>\n";
  return out;
}

}  // namespace servopneu::sim::report
