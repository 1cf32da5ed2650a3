// The batched metrics at width 4, compiled with -mavx2 (never -mfma; contraction is off): called
// only where the CPU has AVX2. Includes no header with inline functions shared with generic code.
#include "core/lanes_x86.h"
#define RINGTUNE_LANE_TYPE lane::V4d
#define RINGTUNE_LANE_NAME Avx2
#include "objectives/batch_group_impl.h"
