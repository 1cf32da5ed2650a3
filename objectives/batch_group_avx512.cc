// The batched metrics at width 8, compiled with -mavx512f -mavx512dq: called only where the CPU
// has them. Includes no header with inline functions shared with generic code.
#include "core/lanes_x86.h"
#define RINGTUNE_LANE_TYPE lane::V8d
#define RINGTUNE_LANE_NAME Avx512
#include "objectives/batch_group_impl.h"
