// Writing a posed result: public, <torqueskin/pose.h> (write_posed_mesh).
#pragma once
#include <torqueskin/pose.h>
