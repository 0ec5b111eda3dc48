#include "app/process_end.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace kytoon::app {

void end_process(int code) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

}  // namespace kytoon::app
