// pathwarp report DIR
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "pathwarp/tools/html_report.h"

namespace pathwarp::cli {

Command AddReportCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Write DIR/report.html for a batch folder (summary.json) or a validation folder "
      "(validation.json): a summary table, figures, plots; self-contained");
  sub->add_option("dir", *dir, "Output folder of pathwarp batch or pathwarp validate")->required();
  return {sub, [dir] {
            const std::string path = WriteBatchReport(*dir);  // before any output
            std::cout << "wrote " << path << "\n";
            return kExitSuccess;
          }};
}

}  // namespace pathwarp::cli
