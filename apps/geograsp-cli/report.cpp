#include "report.hpp"

#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cli {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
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

std::string base64(const std::string& bytes) {
  static const char* const kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = static_cast<unsigned char>(bytes[i]);
    const std::uint32_t b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const std::uint32_t v = (a << 16) | (b << 8) | c;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

// A plot frame 560 x 300 with axes, ticks and labels; points in data units.
class Plot {
 public:
  Plot(std::string title, std::string x_label, std::string y_label, double x0, double x1, double y0, double y1)
      : x0_(x0), x1_(x1 > x0 ? x1 : x0 + 1), y0_(y0), y1_(y1 > y0 ? y1 : y0 + 1) {
    svg_ << "<figure><figcaption>" << escape(title) << "</figcaption><svg "
         << "width=\"560\" height=\"300\" viewBox=\"0 0 560 300\" role=\"img\">"
         << "<rect x=\"60\" y=\"10\" width=\"480\" height=\"240\" fill=\"#fafafa\" stroke=\"#888\"/>";
    for (int k = 0; k <= 4; ++k) {
      const double xv = x0_ + (x1_ - x0_) * k / 4, yv = y0_ + (y1_ - y0_) * k / 4;
      svg_ << "<text x=\"" << X(xv) << "\" y=\"266\" font-size=\"11\" text-anchor=\"middle\">" << tick(xv)
           << "</text><text x=\"54\" y=\"" << Y(yv) + 4 << "\" font-size=\"11\" text-anchor=\"end\">" << tick(yv)
           << "</text>";
    }
    svg_ << "<text x=\"300\" y=\"290\" font-size=\"12\" text-anchor=\"middle\">" << escape(x_label)
         << "</text><text x=\"14\" y=\"130\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 14 130)\">"
         << escape(y_label) << "</text>";
  }
  void dot(double x, double y, const char* colour) {
    svg_ << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(y) << "\" r=\"2.5\" fill=\"" << colour
         << "\" fill-opacity=\"0.7\"/>";
  }
  void segment(double xa, double ya, double xb, double yb, const char* colour) {
    svg_ << "<line x1=\"" << X(xa) << "\" y1=\"" << Y(ya) << "\" x2=\"" << X(xb) << "\" y2=\"" << Y(yb)
         << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>";
  }
  void label(double x, double y, const std::string& text, const char* colour) {
    svg_ << "<text x=\"" << X(x) << "\" y=\"" << Y(y) << "\" font-size=\"12\" fill=\"" << colour << "\">"
         << escape(text) << "</text>";
  }
  void bar(double xa, double xb, double y, const char* colour) {
    svg_ << "<rect x=\"" << X(xa) << "\" y=\"" << Y(y) << "\" width=\"" << std::max(0.0, X(xb) - X(xa) - 1)
         << "\" height=\"" << Y(y0_) - Y(y) << "\" fill=\"" << colour << "\"/>";
  }
  std::string done() { return svg_.str() + "</svg></figure>\n"; }

 private:
  double X(double x) const { return 60 + 480 * (std::clamp(x, x0_, x1_) - x0_) / (x1_ - x0_); }
  double Y(double y) const { return 250 - 240 * (std::clamp(y, y0_, y1_) - y0_) / (y1_ - y0_); }
  static std::string tick(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2g", v);
    return buf;
  }
  double x0_, x1_, y0_, y1_;
  std::ostringstream svg_;
};

std::string histogram(const std::string& title, const std::string& x_label, const std::vector<double>& values,
                      const char* colour) {
  if (values.empty()) return "";
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = std::floor(*lo_it), hi = std::max(std::ceil(*hi_it), lo + 1);
  const int bins = 20;
  std::vector<int> count(bins, 0);
  for (double v : values) ++count[std::size_t(std::min(bins - 1, int((v - lo) / (hi - lo) * bins)))];
  Plot plot(title, x_label, "count", lo, hi, 0, *std::max_element(count.begin(), count.end()));
  for (int b = 0; b < bins; ++b) plot.bar(lo + (hi - lo) * b / bins, lo + (hi - lo) * (b + 1) / bins, count[b], colour);
  return plot.done();
}

// The truth block's success-versus-mu curves: overall and per group of the paper's Table 1.
std::string mu_curves(const json& truth) {
  Plot plot("Success against the friction coefficient (closing the hand on the true shape)", "mu", "success rate",
            0.1, 1.2, 0, 1);
  const std::vector<std::pair<std::string, const char*>> lines = {
      {"all", "#222222"}, {"basic", "#1f77b4"}, {"complex", "#d62728"}, {"ycb", "#2ca02c"}};
  double legend_y = 0.35;
  for (const auto& [name, colour] : lines) {
    const json& block = name == "all" ? truth : truth.value("by_group", json::object()).value(name, json());
    if (!block.is_object() || !block.contains("success_vs_mu")) continue;
    const json& curve = block["success_vs_mu"];
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double mu = curve[i]["mu"].get<double>(), rate = curve[i]["success_rate"].get<double>();
      plot.dot(mu, rate, colour);
      if (i > 0) plot.segment(curve[i - 1]["mu"].get<double>(), curve[i - 1]["success_rate"].get<double>(), mu, rate,
                              colour);
    }
    plot.label(0.95, legend_y, name + " (" + std::to_string(block.value("objects", 0)) + ")", colour);
    legend_y -= 0.08;
  }
  return plot.done();
}

std::string summary_table(const json& summary) {
  std::ostringstream o;
  o << "<table><tr><th>name</th><th>clouds</th><th>failed</th><th>objects</th><th>ok share</th>"
       "<th>mean best rank</th><th>mean time (ms)</th><th>reference: median (mm)</th><th>within 10 mm</th></tr>";
  auto row = [&](const std::string& name, const json& s) {
    const json ref = s.value("reference", json::object());
    o << "<tr><td>" << escape(name) << "</td><td>" << cell(s.value("clouds", json()), 0) << "</td><td>"
      << cell(s.value("failures", json()), 0) << "</td><td>" << cell(s.value("objects", json()), 0) << "</td><td>"
      << cell(s.value("objects_ok_share", json()), 2) << "</td><td>" << cell(s.value("mean_best_rank", json()), 2)
      << "</td><td>" << cell(s.value("mean_time_ms", json()), 1) << "</td><td>" << cell(ref.value("median_mm", json()), 1)
      << "</td><td>" << cell(ref.value("within_10mm", json()), 2) << "</td></tr>";
  };
  for (auto it = summary["by_name"].begin(); it != summary["by_name"].end(); ++it) row(it.key(), it.value());
  row("(all)", summary["overall"]);
  o << "</table>\n";
  return o.str();
}

std::string cloud_card(const json& r, const std::map<std::size_t, std::string>& thumbnails) {
  const std::size_t index = r.value("index", std::size_t(0));
  const std::string path = r.contains("input") ? r["input"].value("path", std::string()) : r.value("path", "");
  std::string status;
  bool good = false;
  if (r.contains("error")) {
    status = "error: " + r["error"].get<std::string>();
  } else {
    int ok = 0, with_grasp = 0;
    for (const json& o : r["objects"]) ok += o["status"] == "ok", with_grasp += !o["grasps"].empty();
    good = with_grasp > 0;
    status = std::to_string(r["objects"].size()) + " objects, " + std::to_string(ok) + " ok";
  }
  std::ostringstream o;
  o << "<div class=\"card " << (good ? "good" : "bad") << "\">";
  const auto t = thumbnails.find(index);
  if (t != thumbnails.end())
    o << "<img alt=\"cloud " << index << "\" src=\"data:image/png;base64," << base64(t->second) << "\">";
  else
    o << "<div class=\"nopic\">no picture</div>";
  o << "<div class=\"cap\"><b>#" << index << " " << escape(r.value("name", std::string())) << "</b><br>"
    << escape(path.substr(path.find_last_of('/') + 1)) << "<br>" << escape(status) << "</div></div>\n";
  return o.str();
}

}  // namespace

std::string report_html(const json& summary, const std::vector<json>& records,
                        const std::map<std::size_t, std::string>& thumbnails) {
  std::vector<double> ranks, distances_mm;
  std::vector<std::pair<double, double>> times;  // (points, ms) per object
  for (const json& r : records) {
    if (r.contains("reference") && r["reference"].contains("distance_m"))
      distances_mm.push_back(r["reference"]["distance_m"].get<double>() * 1000);
    if (!r.contains("objects")) continue;
    for (const json& o : r["objects"]) {
      if (!o["grasps"].empty()) ranks.push_back(o["grasps"][0]["rank"].get<double>());
      if (o.contains("time_ms") && o["time_ms"].is_number())
        times.emplace_back(o["points"].get<double>(), o["time_ms"].get<double>());
    }
  }
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>geograsp batch report</title>\n"
       "<style>body{font-family:sans-serif;margin:0;color:#222}header{background:#1f3b5c;color:#fff;padding:14px 24px}"
       "main{padding:8px 24px}table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:3px 8px;"
       "text-align:right}th{background:#eef}td:first-child{text-align:left}figure{display:inline-block;margin:8px}"
       "figcaption{font-weight:bold}.cards{display:flex;flex-wrap:wrap}.card{width:"
    << 330 << "px;margin:4px;border:2px solid #ccc;font-size:12px}.good{border-color:#2ca02c}.bad{border-color:#d62728}"
       ".card img{display:block;width:100%}.nopic{height:120px;background:#eee;text-align:center;line-height:120px}"
       ".cap{padding:4px}</style></head><body>\n<header><h1>geograsp batch report</h1>"
    << escape(std::to_string(summary.value("inputs", 0)) + " inputs, " + std::to_string(records.size()) +
              " results; geograsp " + summary["generator"].value("version", std::string()))
    << "</header><main>\n<h2>Summary</h2>\n"
    << summary_table(summary);
  if (summary.contains("truth") && summary["truth"].is_object())
    h << "<p>Against ground truth: success rate " << cell(summary["truth"].value("success_rate", json()), 2)
      << ", segmentation recall " << cell(summary["truth"].value("segmentation_recall", json()), 2) << ".</p>\n";
  h << "<h2>Plots</h2>\n";
  if (!times.empty()) {
    double max_points = 0, max_ms = 0;
    for (const auto& [p, ms] : times) max_points = std::max(max_points, p), max_ms = std::max(max_ms, ms);
    Plot plot("Time per object against its size (the paper's Table 3)", "object points", "grasp time (ms)", 0,
              max_points, 0, max_ms);
    for (const auto& [p, ms] : times) plot.dot(p, ms, "#1f77b4");
    h << plot.done();
  } else {
    h << "<p>No per-object timings (output.timings was off).</p>\n";
  }
  if (summary.contains("truth") && summary["truth"].is_object() && summary["truth"].contains("success_vs_mu"))
    h << mu_curves(summary["truth"]);
  h << histogram("Best rank per object", "rank (equation 1)", ranks, "#ff7f0e");
  h << histogram("Distance to the reference grasp", "mean contact distance (mm)", distances_mm, "#2ca02c");
  h << "<h2>Clouds</h2>\n<div class=\"cards\">\n";
  for (const json& r : records) h << cloud_card(r, thumbnails);
  h << "</div></main></body></html>\n";
  return h.str();
}

}  // namespace cli
