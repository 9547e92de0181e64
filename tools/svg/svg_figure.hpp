#pragma once
// Figures as plain SVG: panels stacked over one x axis (time, or whatever x_label says), each with its lines, a legend, and
// dashed vertical markers for events. poise's one SVG writer (the campaign's trial plots and
// poise-plot draw with it). Long series are thinned to the minimum and maximum of each pixel
// column, so a minute at 1 kHz draws the same as it looks and stays a small file. Not RT.

#include <string>
#include <vector>

namespace poise::svg {

struct Series {
  std::string name;
  std::vector<double> t, v;  // same length; t in the figure's time unit
  bool step = false;         // a state: drawn as steps, not slopes
  bool points = false;       // each sample a dot and no line (trials against their impulse)
};

struct Marker {
  double t = 0;
  std::string label;  // short, drawn at the top of the first panel; may be empty
};

struct Panel {
  std::string title, y_label;
  std::vector<Series> series;
  // Non-empty: the y axis is a code axis, tick k labelled y_names[k] (a state's names).
  std::vector<std::string> y_names;
  bool include_zero = true;  // the y range always includes 0
};

struct Figure {
  std::string title;
  std::string x_label = "time (s)";
  double t0 = 0, t1 = 1;
  std::vector<Panel> panels;
  std::vector<Marker> markers;  // across every panel
};

std::string render(const Figure& f);
// Writes render(f) to path; ConfigError(path, field, "cannot write") when it cannot.
void write(const std::string& path, const Figure& f, const std::string& field);

}  // namespace poise::svg
