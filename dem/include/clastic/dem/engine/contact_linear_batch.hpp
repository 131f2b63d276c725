// The linear law's batch kernel lives with the law (contact_linear.hpp, one file per law).
#pragma once

#include "clastic/dem/engine/contact_linear.hpp"
