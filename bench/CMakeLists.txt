# placeholder: benchmarks are being written
