// The batched metrics at width 1 (plain doubles): generic code, any CPU.
#define RINGTUNE_LANE_TYPE double
#define RINGTUNE_LANE_NAME Scalar
#include "objectives/batch_group_impl.h"
