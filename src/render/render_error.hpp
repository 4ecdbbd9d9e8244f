// The one exception type of src/render: EGL or GL could not do what was asked, or a render
// setting or input is out of range. The message says what was tried or names the setting.
#pragma once

#include <stdexcept>

namespace covsim {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace covsim
