float32 CONFIDENCE_UNKNOWN=-1

float32 confidence -1
