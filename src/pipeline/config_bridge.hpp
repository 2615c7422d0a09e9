// Maps the loaded configuration (io::FrlioConfig) onto the pipeline's parameters.
#pragma once

#include "io/config/frlio_config.hpp"
#include "pipeline/lio_pipeline.hpp"

namespace frlio::pipeline {

/// Sections preprocess, mapping/init/initial_cov, accumulator, sync and common.time_sync_en.
inline PipelineParams pipeline_params(const io::FrlioConfig& config) {
  PipelineParams p;
  p.accumulator = config.accumulator;
  p.preprocess = config.preprocess;
  p.estimator = config.estimator;
  p.sync = config.sync;
  p.time_sync_en = config.common.time_sync_en;
  return p;
}

}  // namespace frlio::pipeline
