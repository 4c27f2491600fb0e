this is not xml at all
just words
