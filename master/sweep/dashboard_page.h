// The live dashboard's page (master/sweep/dashboard.html), built into the program so that any
// install of ribo-master serves it.
#pragma once

namespace ribo {

const char* DashboardPage();

}  // namespace ribo
