// odocal.calibrate_many: CalibrateMany (batch.h) on a background thread,
// its items handed to Python in input order through a bounded queue, so that
// a fleet streams with bounded memory and the GIL is free while it runs.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "odocal/batch.h"
#include "odocal/input.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"

namespace odocal::python {
namespace {

namespace py = pybind11;

// Runs CalibrateMany on its own thread; Next() hands over its items in
// order. At most 'capacity' items wait in the queue: the batch thread waits
// for the consumer beyond that. Close() (or destruction) stops the batch
// after the item it is delivering and joins the thread.
class BatchStream {
 public:
  BatchStream(std::vector<std::string> paths, BatchOptions options)
      : paths_(std::move(paths)), options_(std::move(options)) {
    const size_t workers =
        static_cast<size_t>(std::max(1, options_.NumWorkers(paths_.size())));
    capacity_ = options_.window > 0 ? options_.window : 2 * workers;
    thread_ = std::thread([this] { Run(); });
  }
  ~BatchStream() { Close(); }
  BatchStream(const BatchStream&) = delete;
  BatchStream& operator=(const BatchStream&) = delete;

  // The next item, or nullopt when every item was delivered or the stream
  // was closed; 'error' is set when the batch itself failed.
  std::optional<BatchItem> Next(std::string* error) {
    std::unique_lock<std::mutex> lock(mutex_);
    has_item_.wait(lock, [this] { return !queue_.empty() || done_; });
    if (queue_.empty()) {
      *error = error_;
      return std::nullopt;
    }
    BatchItem item = std::move(queue_.front());
    queue_.pop_front();
    has_space_.notify_one();
    return item;
  }

  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
      queue_.clear();  // Undelivered items are dropped.
    }
    has_space_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Run() {
    std::string error;
    const bool ok = CalibrateMany(
        paths_,
        options_,
        [this](const BatchItem& item) {
          std::unique_lock<std::mutex> lock(mutex_);
          has_space_.wait(
              lock, [this] { return stopped_ || queue_.size() < capacity_; });
          if (stopped_) return false;
          queue_.push_back(item);
          has_item_.notify_one();
          return true;
        },
        &error);
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    if (!ok && !stopped_) error_ = error;
    has_item_.notify_all();
  }

  const std::vector<std::string> paths_;
  const BatchOptions options_;
  size_t capacity_ = 1;
  std::mutex mutex_;
  std::condition_variable has_item_;
  std::condition_variable has_space_;
  std::deque<BatchItem> queue_;
  bool done_ = false;
  bool stopped_ = false;
  std::string error_;
  std::thread thread_;  // Last: started once the members above exist.
};

BatchStream* StartBatch(const py::iterable& paths,
                        int jobs,
                        size_t window,
                        const py::object& methods,
                        const std::string& ros_method,
                        const py::kwargs& refinement) {
  BatchOptions options;
  options.calibration = ParseCalibrationOptions(methods, refinement);
  options.calibration.ros_method = ros_method;
  options.jobs = jobs;
  options.window = window;
  // The library's one input loader, as load_dataset() and `odocal batch`:
  // a bag is named as a bag.
  options.loader =
      [](const std::string& path, Dataset* dataset, std::string* error) {
        InputOptions input;
        input.config_hint = "read it with odocal.import_bag(path, config)";
        return LoadInput(path, input, dataset, nullptr, error);
      };
  std::string error;
  if (!options.IsValid(&error)) RaiseUsage(error);
  std::vector<std::string> inputs;
  for (const py::handle& path : paths) inputs.push_back(PathArg(path));
  return new BatchStream(std::move(inputs), std::move(options));
}

}  // namespace

void BindBatch(py::module_& m) {
  py::class_<BatchStream>(
      m, "BatchIterator", R"(The items of calibrate_many(), in input order.

Iterating blocks (without the GIL) until the next dataset in input order is
done. close() (or leaving a ``with`` block) stops the batch.)")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__",
           [](BatchStream& stream) {
             std::string error;
             std::optional<BatchItem> item;
             {
               py::gil_scoped_release release;
               item = stream.Next(&error);
             }
             if (!error.empty()) Raise(GetExceptions().error, error);
             if (!item) throw py::stop_iteration();
             return std::move(*item);
           })
      .def(
          "close",
          [](BatchStream& stream) {
            py::gil_scoped_release release;
            stream.Close();
          },
          "Stops the batch; the items not yet delivered are dropped.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](BatchStream& stream, const py::args&) {
        py::gil_scoped_release release;
        stream.Close();
      });
  m.def("calibrate_many",
        &StartBatch,
        py::arg("paths"),
        py::kw_only(),
        py::arg("jobs") = 1,
        py::arg("window") = 0,
        py::arg("methods") = py::none(),
        py::arg("ros_method") = "",
        "Calibrates every dataset directory of 'paths' like `odocal batch`; "
        "see odocal.calibrate_many.");
}

}  // namespace odocal::python
