#include "io/table.h"

#include <cassert>

namespace wingman::io {

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string MarkdownTable(const Table& table) {
  std::string md = "|";
  for (const std::string& h : table.header) md += " " + h + " |";
  md += "\n|";
  for (std::size_t i = 0; i < table.header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : table.rows) {
    assert(row.size() == table.header.size());
    md += "|";
    for (const std::string& cell : row) md += " " + cell + " |";
    md += "\n";
  }
  return md;
}

std::string HtmlTable(const Table& table) {
  std::string html = "<table>\n<thead><tr>";
  for (const std::string& h : table.header) html += "<th>" + EscapeHtml(h) + "</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    assert(row.size() == table.header.size());
    html += "<tr>";
    for (const std::string& cell : row) html += "<td>" + EscapeHtml(cell) + "</td>";
    html += "</tr>\n";
  }
  return html + "</tbody>\n</table>\n";
}

}  // namespace wingman::io
