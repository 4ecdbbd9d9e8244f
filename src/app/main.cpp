#include <iostream>
#include <string>
#include <vector>

#include "covsim/app/cli.hpp"

int main(int argc, char** argv) {
  return covsim::cli_main(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
