// A table of text cells, written as Markdown (report.md) or HTML (report.html).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace wingman::io {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as the header
};

/// `text` with &, <, >, " and ' as character references.
std::string EscapeHtml(std::string_view text);

/// "| a | b |\n|---|---|\n| 1 | 2 |\n"; cells are written as they are.
std::string MarkdownTable(const Table& table);

/// <table> with <thead> and <tbody>; every cell HTML-escaped.
std::string HtmlTable(const Table& table);

}  // namespace wingman::io
