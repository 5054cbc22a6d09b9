plant: &p {lipm: *p}
