// train_colours: the object detector's colour prototypes from a few marked
// images (docs/colour-training.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "autonomy/perception_tool/colour_training.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

int main(int argc, char** argv) {
  namespace pt = autonomy::perception_tool;
  CLI::App app{
      "train_colours: reads a marks file (YAML: images and their marked objects, each a "
      "rectangle, polygon or mask with its colour) and writes the colour prototypes the "
      "autonomy's object detector reads (models/autonomy/colour_prototypes.yaml). See "
      "docs/colour-training.md."};
  std::string marks, out, extend;
  pt::TrainingOptions options;
  std::vector<double> sigma{options.sigma_hsv[0], options.sigma_hsv[1], options.sigma_hsv[2]};
  app.add_option("marks", marks, "the marks file")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--out", out, "the prototype file to write")->required();
  app.add_option("--extend", extend,
                 "start from this prototype file (its colours keep their prototypes)")
      ->check(CLI::ExistingFile);
  app.add_option("--sigma-hsv", sigma, "standard deviations of hue, saturation, value [0..1]")
      ->expected(3)
      ->capture_default_str();
  app.add_option("--inset", options.inset, "share of a rectangle's ellipse left out at its rim")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  for (double s : sigma) {
    if (!(s > 1e-4 && s <= 10)) {
      std::cerr << "train_colours: --sigma-hsv: expected three numbers in (1e-4, 10]\n";
      return 2;
    }
  }
  options.sigma_hsv = {sigma[0], sigma[1], sigma[2]};
  try {
    autonomy::perception::ColourModel base;
    if (!extend.empty()) base = autonomy::perception::load_colour_model(extend);
    pt::TrainingReport report;
    const auto model = pt::train_colours(marks, options, base, report);
    for (const std::string& line : report.lines) std::cout << line << '\n';
    autonomy::perception::save_colour_model(
        model, out,
        "Colour prototypes of the object detector (models/autonomy/object_perception.yaml).\n"
        "Written by train_colours from " +
            marks + ": " + std::to_string(report.objects) + " marked objects in " +
            std::to_string(report.images) +
            " images. Each prototype is the mean HSV (normalised to 0..1) of one marked object.");
    std::cout << "train_colours: " << report.objects << " prototypes in " << model.classes.size()
              << " colours written to " << out << '\n';
  } catch (const std::exception& e) {
    std::cerr << "train_colours: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
