#include "pictures/run_folder_pictures.hpp"

#include "common/file_output.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/run_plots.hpp"

#include <exception>
#include <string>

namespace hybridnav::pictures {

engine::RunFolderPictures draw_run_folder_pictures(const std::filesystem::path& folder, const worlds::Scenario& s) {
  engine::RunFolderPictures out;
  if (!s.snapshots.times_s.empty()) {
    try {
      out.snapshots = write_run_snapshots(folder);
    } catch (const common::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      out.errors.push_back(std::string("cannot draw the snapshots: ") + e.what());
    }
  }
  if (s.snapshots.plots) {
    try {
      out.plots = write_run_plots(read_run_series({folder}), folder);
    } catch (const common::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      out.errors.push_back(std::string("cannot draw the plots: ") + e.what());
    }
  }
  return out;
}

}  // namespace hybridnav::pictures
