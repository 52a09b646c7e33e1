#include <iostream>

#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/dataset_summary.h"

namespace mubench::cli {

Action AddInspect(CLI::App& app) {
  auto dataset = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  app.add_option("--dataset", *dataset, "Dataset stem DIR/NAME (reads NAME.csv and NAME.json)")->required();
  app.add_flag("--json", *json, "Print the summary as JSON");
  return [dataset, json] {
    std::vector<std::string> warnings;
    const Dataset ds = ReadDataset(*dataset, &warnings);
    for (const auto& w : warnings) Warn(w);
    const DatasetSummary s = Summarize(ds);
    if (*json)
      std::cout << SummaryToJson(s).dump(2) << "\n";
    else
      std::cout << SummaryToText(s);
    return 0;
  };
}

}  // namespace mubench::cli
