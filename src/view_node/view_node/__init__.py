"""Teaching view: the architecture picture and the cockpit displays in a browser, from bus words."""
