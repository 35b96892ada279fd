// `vfit train`: one garment size's deformation rule from its drape dataset.
#include "commands.hpp"

#include "vfit/core/folder_lock.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/train_rule.hpp"

#include <cstdio>
#include <memory>

namespace vfit::app {

void add_train_command(CLI::App& app) {
  struct Args {
    std::string drapes, output;
    pipeline::TrainRuleOptions opt;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("train", "Learn a garment size's deformation rule (PCA + MLP) from its drapes.");
  cmd->footer(
      "Example: vfit train --drapes out/drapes/tshirt-XL -o rules/tshirt-XL.rule\n"
      "Prints explained variance, the cross-validation of hidden size and weight decay, and the test-body errors of\n"
      "the rule beside the baselines (mean drape, ridge regression, nearest training body, PCA floor).\n"
      "The report is also written as the rule's sidecar (RULE.json).");
  cmd->add_option("--drapes", a->drapes, "drape dataset folder (from vfit dataset)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", a->output, "rule file")->required();
  cmd->add_option("--body-components", a->opt.body_components, "body PCA components")->capture_default_str()->check(in_range(1, 500));
  cmd->add_option("--garment-components", a->opt.garment_components, "garment PCA components")->capture_default_str()->check(in_range(1, 500));
  cmd->add_option("--hidden", a->opt.hidden, "hidden sizes to cross-validate")->capture_default_str()->check(in_range(1, 4096));
  cmd->add_option("--decay", a->opt.decay, "weight decays to cross-validate")->capture_default_str()->check(in_range(0.0, 1e6));
  cmd->add_option("--folds", a->opt.folds, "cross-validation folds")->capture_default_str()->check(in_range(2, 100));
  cmd->add_option("--seed", a->opt.mlp.seed, "initialisation seed (of the first network; network k has seed + k)")->capture_default_str();
  cmd->add_option("--ensemble", a->opt.ensemble,
                  "networks of the chosen hidden size and decay, from successive seeds, averaged into the rule (1: one network)")
      ->capture_default_str()
      ->check(in_range(1, 64));
  cmd->add_flag("!--no-skip-layer", a->opt.skip_layer,
                "the plain network (no skip-layer connections: its linear part is not the ridge regression)");
  cmd->add_option("--max-training", a->opt.max_training,
                  "use at most this many training drapes, balanced over size classes (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([a] {
    refuse_overwrite_in("-o", a->output, a->drapes);
    const auto data = pipeline::read_drape_dataset(a->drapes);
    if (data.garment.contains("pattern")) refuse_overwrite("-o", a->output, {data.garment["pattern"].get<std::string>()});
    // One training per rule file at a time (a lock beside it; a killed run's is taken over).
    const std::filesystem::path out = std::filesystem::absolute(a->output);
    const FolderLock lock(out.parent_path(), "vfit train", ".vfit-lock-" + out.filename().string());
    const auto t = pipeline::train_rule(data, a->opt);
    learn::write_rule(a->output, t.rule);
    nlohmann::json side = pipeline::to_json(t.report);
    side["drapes"] = a->drapes;
    side["garment"] = t.rule.garment;
    side["size"] = t.rule.size;
    side["garment_vertices"] = t.rule.garment_vertices();
    side["seed"] = a->opt.mlp.seed;
    side["skip_layer"] = a->opt.skip_layer;
    write_sidecar(a->output, side);
    std::printf("%s-%s: %s", t.rule.garment.c_str(), t.rule.size.c_str(), pipeline::format_report(t.report).c_str());
    std::printf("wrote %s (%d body, %d garment components, %d garment vertices)\n", a->output.c_str(),
                t.rule.body_pca.components(), t.rule.garment_pca.components(), t.rule.garment_vertices());
  });
}

}  // namespace vfit::app
