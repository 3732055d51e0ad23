#include "tools/view/page.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "formats/input_file.h"
#include "tools/view/view_assets.h"

namespace kine::cli::view {

namespace {

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
                   static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 | static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string htmlEscaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// JSON inside <script>: no "<" at all (it could close the element), so "</script>" in a name is harmless.
std::string scriptSafeJson(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

double number(const std::string& cell, int line, const char* column) {
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v)) {
    throw std::invalid_argument("line " + std::to_string(line) + ": expected a number in column " + column + ", found '" + formats::printable(cell.substr(0, 40)) + "'");
  }
  return v;
}

}  // namespace

Curve parseCurveCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  auto cells = [](const std::string& l) {
    std::vector<std::string> out(1);
    for (const char c : l) {
      if (c == ',') out.emplace_back();
      else if (c != '\r') out.back() += c;
    }
    return out;
  };
  if (!std::getline(in, line)) throw std::invalid_argument("line 1: expected a header, found an empty file");
  const std::vector<std::string> header = cells(line);
  auto column = [&](const std::string& name) -> std::size_t {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw std::invalid_argument("line 1: expected a column '" + name + "', found none");
  };
  const std::size_t ce = column("epoch"), ca = column("actions"), cv = column("average_actions");
  Curve curve;
  int number_of_line = 1;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> row = cells(line);
    if (row.size() < header.size()) {
      throw std::invalid_argument("line " + std::to_string(number_of_line) + ": expected " + std::to_string(header.size()) + " columns, found " +
                                  std::to_string(row.size()));
    }
    curve.epoch.push_back(number(row[ce], number_of_line, "epoch"));
    curve.actions.push_back(number(row[ca], number_of_line, "actions"));
    curve.average.push_back(number(row[cv], number_of_line, "average_actions"));
  }
  return curve;
}

std::string indexHtml(const PageInput& in) {
  nlohmann::json config = {
      {"title", in.title},          {"summary", in.summary},         {"kind", in.kind},
      {"model_file", in.model_file}, {"touch_frame", in.touch_frame}, {"door_open_frame", in.door_open_frame},
      {"metres_per_unit", in.metres_per_unit},
  };
  config["fps"] = in.fps > 0 ? nlohmann::json(in.fps) : nlohmann::json(nullptr);
  config["animation"] = in.animation.empty() ? nlohmann::json(nullptr) : nlohmann::json(in.animation);
  if (in.curve != nullptr && !in.curve->epoch.empty()) {
    config["curve"] = {{"epoch", in.curve->epoch}, {"actions", in.curve->actions}, {"average", in.curve->average}};
  } else {
    config["curve"] = nullptr;
  }
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "<link rel=\"icon\" href=\"data:,\">\n";
  html += "<title>kine view: " + htmlEscaped(in.title) + "</title>\n";
  html += "<!-- Written by " + htmlEscaped(in.generator) + " (kine view). The model is inlined below and also beside this page as " +
          htmlEscaped(in.model_file) + ". The script includes three.js " + std::string(threeVersion()) +
          " (MIT licence, see LICENSE.three.txt beside this page). -->\n";
  html += "<script id=\"kine-config\" type=\"application/json\">" + scriptSafeJson(config) + "</script>\n";
  html += "<script id=\"kine-model\" type=\"application/octet-stream\">" + base64(in.model) + "</script>\n";
  html += "</head>\n<body>\n<noscript>This preview needs JavaScript.</noscript>\n<script>";
  html += pageScript();
  html += "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace kine::cli::view
