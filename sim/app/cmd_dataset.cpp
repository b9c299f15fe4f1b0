// aurigasim dataset signs: the YOLO-format traffic-sign dataset (sim/dataset_signs.hpp) and
// the paper's Fig. 9 (a contact sheet of augmented samples with their boxes).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "auriga/sim/dataset_signs.hpp"
#include "auriga/stack/signs.hpp"
#include "commands.hpp"
#include "png.hpp"

namespace auriga::app {
namespace {

struct DatasetCli {
  std::string out, augment = "paper", recipe, backgrounds, split = "0.8,0.1,0.1", contact_sheet;
  int images = 100, imgsz = 640, jobs = 1;
  std::uint64_t seed = 1;
  bool force = false, print_recipe = false, quiet = false;
};

std::array<double, 3> parse_split(const std::string& text) {
  std::array<double, 3> v{};
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n >= 3) break;
    try {
      std::size_t used = 0;
      v[static_cast<std::size_t>(n)] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("--split " + text + ": expected three numbers train,val,test (e.g. 0.8,0.1,0.1)");
    }
    ++n;
  }
  if (n != 3 || std::getline(ss, part, ','))
    throw std::invalid_argument("--split " + text + ": expected three numbers train,val,test (e.g. 0.8,0.1,0.1)");
  return v;
}

void run_dataset_signs(const DatasetCli& c) {
  const sim::DatasetRecipe recipe = c.recipe.empty() ? sim::DatasetRecipe{} : sim::load_recipe(c.recipe);
  if (c.print_recipe) {
    std::cout << sim::recipe_yaml(recipe);
    return;
  }
  if (c.augment != "paper" && c.augment != "none")
    throw std::invalid_argument("--augment " + c.augment + ": expected paper or none");
  if (c.out.empty() && c.contact_sheet.empty()) throw std::invalid_argument("dataset signs: --out is required");
  if (!c.contact_sheet.empty()) {
    if (c.imgsz < 64 || c.imgsz % 4 != 0) throw std::invalid_argument("--imgsz: must be a multiple of 4, >= 64");
    write_png(c.contact_sheet, sim::augmentation_contact_sheet(recipe, c.seed, c.imgsz, c.backgrounds));
    if (!c.quiet) std::cout << "wrote " << c.contact_sheet << "\n";
    if (c.out.empty()) return;
  }
  sim::DatasetOptions o;
  o.out = c.out;
  o.images = c.images;
  o.seed = c.seed;
  o.augment = c.augment == "paper";
  o.backgrounds = c.backgrounds;
  o.split = parse_split(c.split);
  o.imgsz = c.imgsz;
  o.force = c.force;
  o.jobs = c.jobs;
  const bool show = !c.quiet && isatty(STDERR_FILENO) && std::getenv("CI") == nullptr;
  const sim::DatasetSummary s = sim::generate_sign_dataset(o, recipe, [&](int done, int total) {
    if (show && (done % 20 == 0 || done == total)) std::fprintf(stderr, "\rdataset signs: image %d / %d", done, total);
  });
  if (show) std::fprintf(stderr, "\n");
  if (c.quiet) return;
  std::cout << s.images << " images (" << s.rendered << " rendered, " << s.augmented << " augmented; train "
            << s.per_split[0] << ", val " << s.per_split[1] << ", test " << s.per_split[2] << ") in " << c.out << "\n"
            << s.boxes << " boxes: " << s.labelled << " labelled, " << s.truncated << " truncated, " << s.small
            << " small, " << s.occluded << " occluded (not labelled: small or occluded)\n";
  const auto& names = stack::sign_class_names();
  std::cout << "labelled per class:";
  for (std::size_t i = 0; i < names.size(); ++i) std::cout << " " << names[i] << " " << s.per_class[i];
  std::printf("\n%.1f s, %.1f images/s\n", s.seconds, s.images / std::max(1e-9, s.seconds));
}

}  // namespace

void register_dataset(CLI::App& app) {
  CLI::App* dataset = app.add_subcommand("dataset", "Training data generators");
  dataset->require_subcommand(1);
  auto c = std::make_shared<DatasetCli>();
  CLI::App* signs = dataset->add_subcommand(
      "signs", "YOLO-format traffic-sign dataset: rendered frames plus the paper's augmentation (docs/signs.md)");
  signs->add_option("--out", c->out, "output folder (must be empty, or --force)");
  signs->add_option("--images", c->images, "number of images")->check(CLI::Range(1, 10000000));
  signs->add_option("--seed", c->seed, "seed: the same seed, options and recipe give the same bytes");
  signs->add_option("--augment", c->augment, "paper (section 3.3.1: a share of augmented images) or none");
  signs->add_option("--recipe", c->recipe, "recipe YAML of every range (default: --print-recipe)");
  signs->add_option("--backgrounds", c->backgrounds, "folder of photos used as augmentation backgrounds");
  signs->add_option("--split", c->split, "train,val,test shares summing to 1 (default 0.8,0.1,0.1)");
  signs->add_option("--imgsz", c->imgsz, "image width in px (height 3/4 of it), default 640");
  signs->add_option("--jobs", c->jobs, "worker threads (outputs do not depend on it)");
  signs->add_flag("--force", c->force, "replace a previous dataset in a non-empty --out");
  signs->add_option("--contact-sheet", c->contact_sheet, "also write a sheet of augmented samples with boxes (Fig. 9)");
  signs->add_flag("--print-recipe", c->print_recipe, "print the recipe (the default, or --recipe resolved) and exit");
  signs->add_flag("--quiet", c->quiet, "no progress or summary");
  signs->callback([c] { run_dataset_signs(*c); });
}

}  // namespace auriga::app
